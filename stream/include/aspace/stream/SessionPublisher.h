#pragma once
// SessionPublisher: puts one session of a frame source on the bus — the FrameSink every source
// (recording, USB device, network system) feeds. It owns what the bus adds to what the source
// measured: the session name and topics, the run's epoch, the per-session sequence (+1 per frame,
// never reset within a run, so receivers count gaps), the schema stamp, the release time for
// sources without their own capture clock, the latency ledger's published_ns, and the last
// SessionInfo and frame kept for late joiners (StatefulPublisher's cache).
//
// Inputs: FrameSink calls, on the capture thread. Outputs: session/<s> and frames/<s>.
#include <cstdint>
#include <string>

#include "aspace/acquisition/FrameSource.h"
#include "aspace/stream/StatefulPublisher.h"
#include "aspace/wire.pb.h"

namespace aspace::stream {

class SessionPublisher : public acquisition::FrameSink {
 public:
  /// Throws std::invalid_argument for a session name that is not a valid topic suffix.
  SessionPublisher(StatefulPublisher& bus, std::string session, std::uint64_t epoch);

  /// What was opened: the SessionInfo names it from the start, before any descriptor, and keeps
  /// it whatever the source's descriptor says of itself.
  void setSource(proto::SourceKind kind, const std::string& name);

  void onDescriptor(const proto::SessionInfo& descriptor) override;
  void onFrame(proto::MarkerFrame& frame) override;
  void onSourceState(proto::SourceState state, const std::string& detail) override;

  /// The source's own counts, carried in the SessionInfo from its next publication.
  void setSourceCounters(const acquisition::SourceCounters& counters);
  /// Publishes the SessionInfo now (the periodic heartbeat; also on every change).
  void publishInfo();
  /// Stores the SessionInfo for snapshots without publishing it (before anyone can subscribe).
  void keepInfo();

  const std::string& session() const { return info_.session(); }
  const proto::SessionInfo& info() const { return info_; }
  bool hasDescriptor() const { return has_descriptor_; }
  std::uint64_t framesPublished() const { return sequence_; }
  /// Monotonic ns at which the last frame was handed to ZeroMQ.
  std::int64_t lastPublishedNs() const { return last_published_ns_; }
  /// Frames the socket refused (counted, never fatal).
  std::uint64_t sendFailures() const { return send_failures_; }

 private:
  StatefulPublisher& bus_;
  proto::SessionInfo info_;
  std::string frames_topic_;
  std::string session_topic_;
  std::string payload_;  // reused: no allocation per frame once warmed up
  std::uint64_t epoch_;
  std::uint64_t sequence_ = 0;
  std::int64_t last_published_ns_ = 0;
  std::uint64_t send_failures_ = 0;
  bool has_descriptor_ = false;
};

}  // namespace aspace::stream
