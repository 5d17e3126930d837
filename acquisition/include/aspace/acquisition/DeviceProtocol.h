#pragma once
// DeviceProtocol: constants of the framing a USB device uses to send marker frames to aspace
// (docs/usb-device-protocol.md is the specification firmware implements). Every message is
//
//   offset size  field
//   0      4     magic "ASPU" (0x41 0x53 0x50 0x55)
//   4      1     version (1)
//   5      1     type: 1 descriptor (aspace.proto.SessionInfo), 2 frame (aspace.proto.MarkerFrame)
//   6      2     payload length N, little-endian, N <= 16384
//   8      4     device counter, little-endian: +1 per frame message (device frame number)
//   12     4     header CRC-32 of bytes 0..11, little-endian
//   16     N     payload: the serialised protobuf message
//   16+N   4     payload CRC-32 of bytes 16..16+N-1, little-endian
//
// The header has its own CRC so a false magic inside payload bytes is rejected at once, before the
// decoder would wait for (or allocate) the length it claims.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace aspace::acquisition {

enum class DeviceMessageType : std::uint8_t { Descriptor = 1, Frame = 2 };

struct DeviceProtocol {
  static constexpr std::array<std::uint8_t, 4> kMagic{0x41, 0x53, 0x50, 0x55};  // "ASPU"
  static constexpr std::uint8_t kVersion = 1;
  static constexpr std::size_t kHeaderSize = 16;
  static constexpr std::size_t kTrailerSize = 4;
  static constexpr std::size_t kMaxPayload = 16384;
  static constexpr std::size_t kMaxMessage = kHeaderSize + kMaxPayload + kTrailerSize;
};

/// One valid message as the decoder hands it out. `payload` points into the decoder's buffer and
/// is valid only until the callback returns.
struct DeviceMessage {
  DeviceMessageType type = DeviceMessageType::Frame;
  std::uint32_t counter = 0;
  std::span<const std::uint8_t> payload;
};

}  // namespace aspace::acquisition
