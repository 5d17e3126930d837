#include "aspace/stream/SessionPublisher.h"

#include <stdexcept>

#include "aspace/base/Utf8.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Topic.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::stream {

namespace {
// Every string of a SessionInfo must be UTF-8 or no receiver can parse it: a path named by the
// user or a device's own strings may not be (readers already replace what they read, RecordingText).
std::string utf8(std::string s) {
  base::Utf8::replaceInvalid(s);
  return s;
}
void makeUtf8(proto::SessionInfo& info) {
  for (auto& l : *info.mutable_labels()) base::Utf8::replaceInvalid(l);
  for (std::string* s : {info.mutable_source_name(), info.mutable_subject(), info.mutable_marker_set(),
                         info.mutable_up_axis(), info.mutable_source_detail()})
    base::Utf8::replaceInvalid(*s);
}
}  // namespace

SessionPublisher::SessionPublisher(StatefulPublisher& bus, std::string session, std::uint64_t epoch)
    : bus_(bus), epoch_(epoch) {
  if (!Topic::isValidSession(session))
    throw std::invalid_argument("session '" + session + "': expected 1-64 characters of A-Z a-z 0-9 . _ -");
  frames_topic_ = Topic::build(TopicKind::Frames, session);
  session_topic_ = Topic::build(TopicKind::Session, session);
  info_.set_session(std::move(session));
  info_.set_units("m");
  info_.set_epoch(epoch_);
  WireCodec::stamp(info_);
  payload_.reserve(4096);
}

void SessionPublisher::onDescriptor(const proto::SessionInfo& descriptor) {
  // The source says what it measures; the session, run identity, device state and counters are ours.
  proto::SessionInfo next = descriptor;
  next.set_session(info_.session());
  next.set_epoch(epoch_);
  next.set_units("m");
  if (info_.source() != proto::SOURCE_UNSPECIFIED) next.set_source(info_.source());
  if (!info_.source_name().empty()) next.set_source_name(info_.source_name());
  next.set_source_state(info_.source_state());
  next.set_source_detail(info_.source_detail());
  next.set_source_frames_lost(info_.source_frames_lost());
  next.set_source_gaps(info_.source_gaps());
  next.set_source_errors(info_.source_errors());
  makeUtf8(next);
  info_.Swap(&next);
  has_descriptor_ = true;
  publishInfo();
}

void SessionPublisher::setSource(proto::SourceKind kind, const std::string& name) {
  info_.set_source(kind);
  info_.set_source_name(utf8(name));
}

void SessionPublisher::onFrame(proto::MarkerFrame& frame) {
  const std::int64_t now = MonotonicClock::nowNs();
  frame.set_session(info_.session());
  frame.set_epoch(epoch_);
  frame.set_sequence(sequence_++);
  // A recording has no capture clock of its own: the release is its capture.
  if (frame.capture_ns() == 0) frame.set_capture_ns(now);
  auto* latency = frame.mutable_latency();
  latency->set_capture_ns(frame.capture_ns());
  latency->set_published_ns(MonotonicClock::nowNs());
  WireCodec::stamp(frame);
  frame.SerializeToString(&payload_);
  if (!bus_.send(frames_topic_, payload_)) ++send_failures_;
  last_published_ns_ = latency->published_ns();
}

void SessionPublisher::onSourceState(proto::SourceState state, const std::string& detail) {
  info_.set_source_state(state);
  info_.set_source_detail(utf8(detail));
  publishInfo();
}

void SessionPublisher::setSourceCounters(const acquisition::SourceCounters& c) {
  info_.set_source_frames_lost(c.frames_lost);
  info_.set_source_gaps(c.gaps);
  info_.set_source_errors(c.errors);
}

void SessionPublisher::keepInfo() {
  WireCodec::stamp(info_);
  info_.SerializeToString(&payload_);
  bus_.keep(session_topic_, payload_);
}

void SessionPublisher::publishInfo() {
  info_.set_published_ns(MonotonicClock::nowNs());
  WireCodec::stamp(info_);
  info_.SerializeToString(&payload_);
  bus_.send(session_topic_, payload_);
}

}  // namespace aspace::stream
