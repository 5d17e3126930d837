#pragma once
// Crc32: the checksum of the USB device framing (docs/usb-device-protocol.md). CRC-32/ISO-HDLC,
// the one zlib, Ethernet and PNG use: reflected polynomial 0xEDB88320, initial value and final XOR
// 0xFFFFFFFF, check value crc("123456789") = 0xCBF43926. Computed slicing-by-8 (eight 256-entry
// tables built at compile time) because the decoder checksums every byte a device sends.
#include <cstddef>
#include <cstdint>
#include <span>

namespace aspace::acquisition {

class Crc32 {
 public:
  /// CRC-32 of `bytes`.
  static std::uint32_t of(std::span<const std::uint8_t> bytes) { return finish(update(start(), bytes)); }

  /// Incremental form: finish(update(update(start(), a), b)) == of(a ++ b).
  static constexpr std::uint32_t start() { return 0xFFFFFFFFu; }
  static std::uint32_t update(std::uint32_t state, std::span<const std::uint8_t> bytes);
  static constexpr std::uint32_t finish(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }
};

}  // namespace aspace::acquisition
