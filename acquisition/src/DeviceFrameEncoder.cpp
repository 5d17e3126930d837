#include "aspace/acquisition/DeviceFrameEncoder.h"

#include <stdexcept>

#include "aspace/acquisition/Crc32.h"

namespace aspace::acquisition {
namespace {

void putLe32(std::uint8_t* p, std::uint32_t v) {
  p[0] = std::uint8_t(v);
  p[1] = std::uint8_t(v >> 8);
  p[2] = std::uint8_t(v >> 16);
  p[3] = std::uint8_t(v >> 24);
}

std::span<const std::uint8_t> bytesOf(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace

void DeviceFrameEncoder::append(DeviceMessageType type, std::uint32_t counter, std::span<const std::uint8_t> payload,
                                std::string& out) {
  if (payload.size() > DeviceProtocol::kMaxPayload)
    throw std::length_error("device message payload of " + std::to_string(payload.size()) +
                            " bytes, the protocol allows at most " + std::to_string(DeviceProtocol::kMaxPayload));
  std::uint8_t header[DeviceProtocol::kHeaderSize];
  for (int i = 0; i < 4; ++i) header[i] = DeviceProtocol::kMagic[i];
  header[4] = DeviceProtocol::kVersion;
  header[5] = static_cast<std::uint8_t>(type);
  header[6] = std::uint8_t(payload.size());
  header[7] = std::uint8_t(payload.size() >> 8);
  putLe32(header + 8, counter);
  putLe32(header + 12, Crc32::of({header, 12}));
  std::uint8_t trailer[4];
  putLe32(trailer, Crc32::of(payload));
  out.append(reinterpret_cast<const char*>(header), sizeof header);
  out.append(reinterpret_cast<const char*>(payload.data()), payload.size());
  out.append(reinterpret_cast<const char*>(trailer), sizeof trailer);
}

void DeviceFrameEncoder::appendDescriptor(const proto::SessionInfo& info, std::string& out) {
  const std::string payload = info.SerializeAsString();
  append(DeviceMessageType::Descriptor, 0, bytesOf(payload), out);
}

void DeviceFrameEncoder::appendFrame(std::uint32_t counter, const proto::MarkerFrame& frame, std::string& out) {
  const std::string payload = frame.SerializeAsString();
  append(DeviceMessageType::Frame, counter, bytesOf(payload), out);
}

}  // namespace aspace::acquisition
