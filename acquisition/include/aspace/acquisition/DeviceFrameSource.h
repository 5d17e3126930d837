#pragma once
// DeviceFrameSource: the shared path from a device's bytes to wire messages. Every completed USB
// transfer (or, in tests and benchmarks, any chunk of bytes) goes through consume(): the framing
// decoder, protobuf parsing into reused messages, consistency checks against the descriptor,
// device-counter gap accounting and the host timestamp, then the sink. The libusb layer only
// calls consume(); so a test feeding bytes runs exactly the code a device runs through.
#include <cstdint>
#include <span>
#include <string>

#include "aspace/acquisition/DeviceFrameDecoder.h"
#include "aspace/acquisition/FrameSource.h"
#include "aspace/wire.pb.h"

namespace aspace::acquisition {

struct DeviceSourceCounters {
  std::uint64_t descriptors = 0;     ///< descriptors accepted
  std::uint64_t frames = 0;          ///< frames handed to the sink
  std::uint64_t gaps = 0;            ///< forward jumps of the device counter
  std::uint64_t frames_lost = 0;     ///< counter values skipped by those jumps
  std::uint64_t counter_resets = 0;  ///< counter went backwards (device restarted its numbering)
  std::uint64_t invalid = 0;         ///< intact messages rejected: unparseable or inconsistent
  std::uint64_t before_descriptor = 0;  ///< frames dropped because no descriptor has arrived yet
};

class DeviceFrameSource {
 public:
  /// max_payload as for DeviceFrameDecoder. The sink gets onDescriptor() and onFrame() (frame =
  /// frames handed over so far, pass 0, capture_ns = the chunk's completion time).
  explicit DeviceFrameSource(FrameSink& sink, std::size_t max_payload = DeviceProtocol::kMaxPayload);
  /// Sends what follows to another sink.
  void rebind(FrameSink& sink) { sink_ = &sink; }

  /// One chunk of device bytes received at completion_ns (host monotonic clock).
  void consume(std::span<const std::uint8_t> bytes, std::int64_t completion_ns);
  /// The device went away: drop partial bytes and the counter baseline (the descriptor is kept,
  /// a returning device sends it again anyway).
  void detach();

  bool hasDescriptor() const { return has_descriptor_; }
  const proto::SessionInfo& descriptor() const { return descriptor_; }
  const DeviceSourceCounters& counters() const { return counters_; }
  const DeviceFrameDecoder& decoder() const { return decoder_; }
  /// The counts a FrameSource reports: errors are rejected messages, frames before any
  /// descriptor and framing faults together.
  SourceCounters sourceCounters() const;
  /// Why the most recent intact message was rejected ("" if none was).
  const std::string& lastError() const { return last_error_; }

 private:
  void onMessage(const DeviceMessage& message, std::int64_t completion_ns);
  void acceptDescriptor(const DeviceMessage& message);
  void acceptFrame(const DeviceMessage& message, std::int64_t completion_ns);
  void countCounter(std::uint32_t counter);
  void invalid(std::string why);

  FrameSink* sink_;
  DeviceFrameDecoder decoder_;
  proto::SessionInfo descriptor_;
  proto::SessionInfo incoming_descriptor_;
  proto::MarkerFrame frame_;  // reused: parsing into it allocates nothing once warmed up
  bool has_descriptor_ = false;
  bool has_counter_ = false;
  std::uint32_t last_counter_ = 0;
  DeviceSourceCounters counters_;
  std::string last_error_;
};

}  // namespace aspace::acquisition
