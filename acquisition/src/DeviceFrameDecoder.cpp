#include "aspace/acquisition/DeviceFrameDecoder.h"

#include <algorithm>
#include <stdexcept>

#include "aspace/acquisition/Crc32.h"

namespace aspace::acquisition {
namespace {

std::uint32_t le32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

}  // namespace

DeviceFrameDecoder::DeviceFrameDecoder(std::size_t max_payload) : max_payload_(max_payload) {
  if (max_payload > DeviceProtocol::kMaxPayload)
    throw std::invalid_argument("device decoder payload limit " + std::to_string(max_payload) +
                                " exceeds the protocol's " + std::to_string(DeviceProtocol::kMaxPayload));
  // Two maximal messages: after compaction at most one incomplete message remains, so there is
  // always room for the next chunk's bytes.
  buffer_.resize(2 * (DeviceProtocol::kHeaderSize + max_payload_ + DeviceProtocol::kTrailerSize));
}

void DeviceFrameDecoder::reset() {
  counters_.skipped_bytes += size_;
  size_ = 0;
}

void DeviceFrameDecoder::reject(std::size_t& pos, std::uint64_t& counter, const char* what) {
  ++counter;
  last_error_ = what;
  // Skip only the first magic byte: a real message may begin inside the rejected bytes.
  ++pos;
  ++counters_.skipped_bytes;
}

bool DeviceFrameDecoder::next(std::size_t& pos, DeviceMessage& out) {
  const std::uint8_t* b = buffer_.data();
  const auto& magic = DeviceProtocol::kMagic;
  for (;;) {
    // Search for the first magic byte, then compare the rest (memchr: the garbage scan is cheap).
    const void* hit = pos < size_ ? std::memchr(b + pos, magic[0], size_ - pos) : nullptr;
    const std::size_t at = hit ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(hit) - b) : size_;
    counters_.skipped_bytes += at - pos;
    pos = at;
    if (pos == size_) return false;
    const std::size_t avail = size_ - pos;
    const std::size_t cmp = std::min<std::size_t>(avail, magic.size());
    if (std::memcmp(b + pos, magic.data(), cmp) != 0) {
      ++pos;
      ++counters_.skipped_bytes;
      continue;
    }
    if (avail < DeviceProtocol::kHeaderSize) return false;  // a magic (prefix) that needs more bytes
    const std::uint8_t* h = b + pos;
    if (Crc32::of({h, 12}) != le32(h + 12)) {
      reject(pos, counters_.bad_header, "header CRC mismatch");
      continue;
    }
    if (h[4] != DeviceProtocol::kVersion) {
      last_error_ = "protocol version " + std::to_string(h[4]) + ", expected " + std::to_string(DeviceProtocol::kVersion);
      ++counters_.bad_version;
      ++pos;
      ++counters_.skipped_bytes;
      continue;
    }
    const std::size_t length = std::size_t(h[6]) | std::size_t(h[7]) << 8;
    if (length > max_payload_) {
      last_error_ = "payload length " + std::to_string(length) + " exceeds the limit of " + std::to_string(max_payload_);
      ++counters_.bad_length;
      ++pos;
      ++counters_.skipped_bytes;
      continue;
    }
    const std::size_t total = DeviceProtocol::kHeaderSize + length + DeviceProtocol::kTrailerSize;
    if (avail < total) return false;
    const std::uint8_t* payload = h + DeviceProtocol::kHeaderSize;
    if (Crc32::of({payload, length}) != le32(payload + length)) {
      reject(pos, counters_.bad_payload, "payload CRC mismatch");
      continue;
    }
    const std::uint8_t type = h[5];
    if (type != static_cast<std::uint8_t>(DeviceMessageType::Descriptor) &&
        type != static_cast<std::uint8_t>(DeviceMessageType::Frame)) {
      // Intact but unknown: a newer device's message; skip it whole.
      last_error_ = "unknown message type " + std::to_string(type);
      ++counters_.unknown_type;
      counters_.skipped_bytes += total;
      pos += total;
      continue;
    }
    out.type = static_cast<DeviceMessageType>(type);
    out.counter = le32(h + 8);
    out.payload = {payload, length};
    ++counters_.messages;
    counters_.message_bytes += total;
    pos += total;
    return true;
  }
}

void DeviceFrameDecoder::compact(std::size_t pos) {
  if (pos == 0) return;
  std::memmove(buffer_.data(), buffer_.data() + pos, size_ - pos);
  size_ -= pos;
}

}  // namespace aspace::acquisition
