#pragma once
// DevicePublisher: the publishing end of the device path. A DeviceFrameSink that puts what a
// device sends onto the bus exactly as the file replayer does: SessionInfo on session/<s>,
// MarkerFrame on frames/<s>, per-session sequence and epoch, the latest of each kept in the state
// cache for late joiners. It adds what only a live source has: whether the device is attached
// (SessionInfo.source_state/_detail) and the device-counter gaps, so an unplug is visible in the
// session's state while the session itself lives on.
#include <cstdint>
#include <string>

#include "aspace/acquisition/DeviceFrameSource.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/StateCache.h"
#include "aspace/wire.pb.h"

namespace aspace::stream {

class DevicePublisher : public acquisition::DeviceFrameSink {
 public:
  /// `cache` may be null (no state endpoint). Throws std::invalid_argument for a bad session name.
  DevicePublisher(Publisher& publisher, StateCache* cache, std::string session, std::string source_name,
                  std::uint64_t epoch);

  void onDescriptor(const proto::SessionInfo& info) override;
  void onFrame(proto::MarkerFrame& frame) override;

  /// Attached / gone, with a reason; publishes the SessionInfo at once.
  void setSourceState(proto::SourceState state, std::string detail);
  /// Copies the source's gap and error counts into the SessionInfo (published with the next info).
  void updateCounters(const acquisition::DeviceFrameSource& source);
  /// Publishes the SessionInfo now (periodic heartbeat and on every change).
  void publishInfo();

  const proto::SessionInfo& info() const { return info_; }
  std::uint64_t framesPublished() const { return sequence_; }
  /// Monotonic ns at which the last frame was handed to ZeroMQ.
  std::int64_t lastPublishedNs() const { return last_published_ns_; }

 private:
  Publisher& publisher_;
  StateCache* cache_;
  proto::SessionInfo info_;
  std::string frames_topic_;
  std::string session_topic_;
  std::string payload_;
  std::uint64_t sequence_ = 0;
  std::uint64_t epoch_;
  std::int64_t last_published_ns_ = 0;
};

}  // namespace aspace::stream
