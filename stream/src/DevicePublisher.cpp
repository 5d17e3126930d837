#include "aspace/stream/DevicePublisher.h"

#include <stdexcept>

#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Topic.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::stream {

DevicePublisher::DevicePublisher(Publisher& publisher, StateCache* cache, std::string session, std::string source_name,
                                 std::uint64_t epoch)
    : publisher_(publisher), cache_(cache), epoch_(epoch) {
  if (!Topic::isValidSession(session))
    throw std::invalid_argument("session '" + session + "': expected 1-64 characters of A-Z a-z 0-9 . _ -");
  frames_topic_ = Topic::build(TopicKind::Frames, session);
  session_topic_ = Topic::build(TopicKind::Session, session);
  info_.set_session(session);
  info_.set_source(proto::SOURCE_DEVICE);
  info_.set_source_name(std::move(source_name));
  info_.set_units("m");
  info_.set_epoch(epoch_);
  info_.set_source_state(proto::SOURCE_DISCONNECTED);
  WireCodec::stamp(info_);
  payload_.reserve(4096);
}

void DevicePublisher::onDescriptor(const proto::SessionInfo& device) {
  // The device says what it measures; the session, source and run identity stay ours.
  info_.mutable_labels()->CopyFrom(device.labels());
  info_.set_rate_hz(device.rate_hz());
  info_.set_source_rate_hz(device.source_rate_hz() > 0 ? device.source_rate_hz() : device.rate_hz());
  info_.set_up_axis(device.up_axis());
  info_.set_subject(device.subject());
  info_.set_marker_set(device.marker_set());
  info_.set_frame_count(0);
  info_.set_looping(false);
  publishInfo();
}

void DevicePublisher::onFrame(proto::MarkerFrame& frame) {
  frame.set_session(info_.session());
  frame.set_epoch(epoch_);
  frame.set_sequence(sequence_);
  frame.set_frame(static_cast<std::uint32_t>(sequence_));  // live: frames since the session began
  frame.set_pass(0);
  ++sequence_;
  WireCodec::stamp(frame);
  const std::int64_t now = MonotonicClock::nowNs();
  frame.mutable_latency()->set_published_ns(now);
  frame.SerializeToString(&payload_);
  publisher_.sendRaw(frames_topic_, payload_);
  last_published_ns_ = now;
  if (cache_) cache_->update(frames_topic_, payload_);
}

void DevicePublisher::setSourceState(proto::SourceState state, std::string detail) {
  info_.set_source_state(state);
  info_.set_source_detail(std::move(detail));
  publishInfo();
}

void DevicePublisher::updateCounters(const acquisition::DeviceFrameSource& source) {
  const auto& c = source.counters();
  const auto& d = source.decoder().counters();
  info_.set_source_frames_lost(c.frames_lost);
  info_.set_source_gaps(c.gaps);
  info_.set_source_errors(c.invalid + c.before_descriptor + d.bad_header + d.bad_payload + d.bad_length + d.bad_version);
}

void DevicePublisher::publishInfo() {
  info_.set_published_ns(MonotonicClock::nowNs());
  WireCodec::stamp(info_);
  info_.SerializeToString(&payload_);
  publisher_.sendRaw(session_topic_, payload_);
  if (cache_) cache_->update(session_topic_, payload_);
}

}  // namespace aspace::stream
