#pragma once
// DeviceFrameDecoder: bytes from a device, in whatever chunks its transfers deliver, -> the valid
// messages of the device framing (DeviceProtocol.h). It resynchronises after garbage by searching
// for the next magic, rejects headers whose CRC fails or whose length exceeds the limit before
// waiting for that length, rejects payloads whose CRC fails, and handles messages split across
// chunks or packed several per chunk. Its buffer is sized once at construction (two maximal
// messages): feeding never allocates, whatever a length field says.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "aspace/acquisition/DeviceProtocol.h"

namespace aspace::acquisition {

struct DeviceDecoderCounters {
  std::uint64_t bytes = 0;          ///< bytes fed
  std::uint64_t messages = 0;       ///< valid messages handed out
  std::uint64_t message_bytes = 0;  ///< bytes of those messages, framing included
  std::uint64_t skipped_bytes = 0;  ///< bytes discarded (garbage, rejected or unknown messages)
  std::uint64_t bad_header = 0;     ///< a magic whose header CRC failed
  std::uint64_t bad_version = 0;    ///< a valid header of another protocol version
  std::uint64_t bad_length = 0;     ///< a valid header whose length exceeds the limit
  std::uint64_t bad_payload = 0;    ///< a complete message whose payload CRC failed
  std::uint64_t unknown_type = 0;   ///< a valid message of a type this version does not know (skipped)
  /// Every byte fed is accounted once: bytes == message_bytes + skipped_bytes + buffered().
};

class DeviceFrameDecoder {
 public:
  /// max_payload: largest payload accepted, at most DeviceProtocol::kMaxPayload (throws
  /// std::invalid_argument otherwise).
  explicit DeviceFrameDecoder(std::size_t max_payload = DeviceProtocol::kMaxPayload);

  /// Appends one chunk and calls sink(const DeviceMessage&) for every valid message completed.
  template <class Sink>
  void feed(std::span<const std::uint8_t> bytes, Sink&& sink) {
    while (!bytes.empty()) {
      const std::size_t n = std::min(bytes.size(), buffer_.size() - size_);
      std::memcpy(buffer_.data() + size_, bytes.data(), n);
      size_ += n;
      counters_.bytes += n;
      bytes = bytes.subspan(n);
      std::size_t pos = 0;
      DeviceMessage message;
      while (next(pos, message)) sink(static_cast<const DeviceMessage&>(message));
      compact(pos);
    }
  }

  /// Drops buffered bytes (counted as skipped), e.g. when the device went away mid-message.
  void reset();

  std::size_t buffered() const { return size_; }
  std::size_t maxPayload() const { return max_payload_; }
  const DeviceDecoderCounters& counters() const { return counters_; }
  /// Why the most recent rejection happened ("" if none).
  const std::string& lastError() const { return last_error_; }

 private:
  /// Finds the next valid message at or after pos; advances pos past what it consumed.
  bool next(std::size_t& pos, DeviceMessage& out);
  void compact(std::size_t pos);
  void reject(std::size_t& pos, std::uint64_t& counter, const char* what);

  std::vector<std::uint8_t> buffer_;
  std::size_t size_ = 0;
  std::size_t max_payload_;
  DeviceDecoderCounters counters_;
  std::string last_error_;
};

}  // namespace aspace::acquisition
