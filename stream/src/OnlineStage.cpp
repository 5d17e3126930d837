#include "aspace/stream/OnlineStage.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <thread>

#include "aspace/acquisition/SessionMarkerSet.h"
#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/StateClient.h"

namespace aspace::stream {

using analysis::PhaseTrackerEvent;
using analysis::TrackingStatus;

namespace {

// Cadence from the stride rate: two steps a stride, sixty seconds a minute.
constexpr double kStepsPerMinutePerStrideHz = 120.0;
// Messages handled per drain at most: state requests are answered between drains, under load too.
constexpr int kMaxMessagesPerDrain = 4096;
proto::TrackingStatus wireStatus(TrackingStatus s) {
  switch (s) {
    case TrackingStatus::Acquiring: return proto::TRACKING_ACQUIRING;
    case TrackingStatus::Locked: return proto::TRACKING_LOCKED;
    case TrackingStatus::Coasting: return proto::TRACKING_COASTING;
    case TrackingStatus::Lost: return proto::TRACKING_LOST;
  }
  return proto::TRACKING_UNSPECIFIED;
}
}  // namespace

struct OnlineStage::Session {
  std::string name;
  proto::SessionInfo info;
  bool has_info = false;
  std::unique_ptr<analysis::SessionTracker> tracker;
  std::string unusable;  // why the labels cannot be tracked ("" = usable)
  std::vector<double> xyz;
  proto::PhaseState state;
  proto::PhaseEvent event;
  std::string phase_topic, session_topic;
  SequenceStats* sequence = nullptr;  // this session's input accounting (owned by sequences_)
  std::string* phase_cache = nullptr;  // its phase/<s> value in the state cache (set on first publish)
  bool phase_queued = false;           // its PhaseState waits in outgoing_
  std::uint64_t phase_sequence = 0, event_sequence = 0;
  std::uint64_t frames = 0;
  double pass_duration_s = 0;  // one pass of a looping file, to keep the tracker's clock increasing
  proto::TrackingStatus last_status = proto::TRACKING_ACQUIRING;
  std::uint32_t last_pass = 0;
  bool pass_reset = false;  // the last frame began a new loop pass: the tracker was reset
  std::int64_t stride_base = 0;  // strides completed before the tracker's last reset
  // Stride numbering has one owner: the session's number of a tracker stride, continuing across
  // resets; and the reset that carries the tracker's count into the base.
  std::uint32_t sessionStride(std::int64_t tracker_stride) const {
    return static_cast<std::uint32_t>(stride_base + tracker_stride);
  }
  void restartTracker() {
    stride_base += tracker->estimate().stride_index;
    tracker->reset();
  }
  std::int64_t last_input_ns = 0;  // last frame or SessionInfo (idle expiry)
  std::string conflict;            // a two-publisher report waiting for the next events
  bool first_stride_pending = false;  // an unmeasured crossing went by: the next stride is the first measured
};

OnlineStage::OnlineStage(zmq::context_t& context, std::shared_ptr<const analysis::OnlineModel> model, OnlineStageOptions options)
    : context_(context),
      model_(std::move(model)),
      options_(std::move(options)),
      subscriber_(context, SubscriberOptions{options_.hwm}),
      publisher_(context, options_.publish, PublisherOptions{options_.hwm, 200}) {
  if (options_.publish_batch < 1) options_.publish_batch = 1;
  outgoing_.reserve(static_cast<std::size_t>(options_.publish_batch) + 8);
  epoch_ = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  if (options_.state != "-")
    state_ = std::make_unique<StateServer>(
        context, options_.state.empty() ? Endpoint::withPortOffset(publisher_.endpoint(), 1) : options_.state);
  if (options_.frame_state_endpoints.empty())
    for (const auto& e : options_.frame_endpoints) options_.frame_state_endpoints.push_back(Endpoint::withPortOffset(e, 1));
  // Sharded: frames/<s> is subscribed to as each session of the shard appears (onSessionInfo).
  if (!options_.shard.sharded()) subscriber_.subscribe(Topic::prefix(TopicKind::Frames));
  subscriber_.subscribe(Topic::prefix(TopicKind::Session));
  for (const auto& e : options_.frame_endpoints) subscriber_.connect(e);
}

OnlineStage::~OnlineStage() = default;

void OnlineStage::requestSnapshots() {
  flushOutputs();  // the request may wait up to 100 ms per endpoint
  last_snapshot_ns_ = MonotonicClock::nowNs();
  StateClient client(context_);
  std::vector<Envelope> entries;
  for (const auto& e : options_.frame_state_endpoints) {
    if (e.empty() || e == "-") continue;
    ++counters_.snapshot_requests;
    entries.clear();
    client.fetch(e, "", 100, entries);
    for (auto& entry : entries)
      if (auto* info = std::get_if<proto::SessionInfo>(&entry.message)) onSessionInfo(*info);
  }
}

void OnlineStage::note(const std::string& line) {
  if (options_.log) *options_.log << "online: " << line << "\n" << std::flush;
}

void OnlineStage::onSessionInfo(const proto::SessionInfo& info) {
  if (!options_.shard.owns(info.session())) {
    ++counters_.infos_other_shard;
    return;
  }
  const std::int64_t now = MonotonicClock::nowNs();
  auto it = sessions_.find(info.session());
  if (it != sessions_.end() && it->second->sequence->rival_epoch != 0 &&
      info.epoch() == it->second->sequence->rival_epoch) {
    ++counters_.infos_rival;  // the second publisher's description must not replace the first's
    return;
  }
  if (it == sessions_.end() && sessions_.size() >= options_.max_sessions) {
    if (now >= next_sweep_ns_) expireIdle(now);  // at most once a second, however many are refused
    if (sessions_.size() >= options_.max_sessions) {
      ++counters_.sessions_refused;
      if (now - last_refusal_note_ns_ > 10'000'000'000) {
        last_refusal_note_ns_ = now;
        note("session cap reached (" + std::to_string(options_.max_sessions) + " sessions, --max-sessions): session " +
             info.session() + " refused (" + std::to_string(counters_.sessions_refused) + " refused so far)");
      }
      return;
    }
  }
  if (it == sessions_.end()) {
    auto s = std::make_unique<Session>();
    s->name = info.session();
    s->phase_topic = Topic::build(TopicKind::Phase, s->name);
    s->session_topic = Topic::build(TopicKind::Session, s->name);
    s->state.set_session(s->name);
    s->event.set_session(s->name);
    s->sequence = &sequences_.stream(s->name);
    it = sessions_.emplace(s->name, std::move(s)).first;
    session_index_.insert(&it->second->name, it->second.get());
    ++counters_.sessions;
    if (options_.shard.sharded()) subscriber_.subscribe(Topic::prefix(TopicKind::Frames, it->second->name));
  }
  Session& s = *it->second;
  s.last_input_ns = now;
  const bool same = s.has_info && s.info.epoch() == info.epoch() && s.info.labels_size() == info.labels_size() &&
                    std::equal(s.info.labels().begin(), s.info.labels().end(), info.labels().begin()) &&
                    s.info.marker_set() == info.marker_set() && s.info.marker_set_json() == info.marker_set_json();
  s.info = info;
  s.has_info = true;
  s.pass_duration_s = info.rate_hz() > 0 && info.frame_count() > 0 ? info.frame_count() / info.rate_hz() : 0;
  // Late joiners of our output see the session described as the capture described it.
  std::string bytes;
  proto::SessionInfo copy = info;
  WireCodec::stamp(copy);
  copy.SerializeToString(&bytes);
  cache_.update(s.session_topic, bytes);
  if (same && (s.tracker || !s.unusable.empty())) return;
  std::vector<std::string> labels(info.labels().begin(), info.labels().end());
  const char up = info.up_axis().size() == 1 ? info.up_axis()[0] : 0;
  try {
    // The set the capture chose offline (with every marker's samples at hand) or was given.
    const auto set = acquisition::sessionMarkerSet(info);
    const double rate = info.rate_hz() > 0 ? info.rate_hz() : 30.0;
    if (info.marker_set_json().empty()) {  // a preset or none: its binding depends on the labels alone
      std::string key = info.marker_set();
      for (const auto& l : labels) (key += '\0') += l;
      auto bound = bindings_.find(key);
      if (bound == bindings_.end()) {
        if (bindings_.size() >= kBindingCacheLimit) bindings_.clear();
        bound = bindings_.emplace(std::move(key), analysis::SessionTracker::bindLabels(labels, set.get())).first;
      }
      s.tracker = std::make_unique<analysis::SessionTracker>(model_, bound->second, labels.size(), up, rate);
    } else {
      s.tracker = std::make_unique<analysis::SessionTracker>(model_, labels, up, rate, set.get());
    }
    s.unusable.clear();
    s.xyz.assign(static_cast<std::size_t>(s.tracker->markerCount()) * 3, NAN);
  } catch (const std::exception& e) {
    s.tracker.reset();
    s.unusable = e.what();
  }
  s.last_status = proto::TRACKING_ACQUIRING;
}

OnlineStage::Session* OnlineStage::trackedSessionOf(const proto::MarkerFrame& frame) {
  Session* found = session_index_.find(frame.session());
  if (!found && !options_.shard.owns(frame.session())) {
    ++counters_.frames_other_shard;  // another shard's session whose name starts with one of ours
    return nullptr;
  }
  if (!found || !found->has_info) {
    ++counters_.frames_without_info;
    // At the session cap a snapshot could add nothing: do not ask (each answer may be thousands).
    if (sessions_.size() < options_.max_sessions &&
        MonotonicClock::nowNs() - last_snapshot_ns_ > static_cast<std::int64_t>(options_.snapshot_retry_s * 1e9))
      requestSnapshots();
    return nullptr;
  }
  if (!found->tracker) {
    ++counters_.frames_unusable;
    return nullptr;
  }
  return found;
}

bool OnlineStage::acceptSequence(Session& s, const proto::MarkerFrame& frame) {
  const SequenceTracker::Observation seen = SequenceTracker::observe(*s.sequence, frame.epoch(), frame.sequence());
  if (seen.conflict) {
    ++counters_.publisher_conflicts;
    s.conflict = "two publishers of session " + s.name + " (runs " + std::to_string(frame.epoch()) + " and " +
                 std::to_string(s.sequence->rival_epoch) + "): following run " + std::to_string(frame.epoch()) +
                 ", the other's messages are dropped";
    note(s.conflict);
  }
  switch (seen.verdict) {
    case SequenceVerdict::Stale: ++counters_.frames_stale; return false;
    case SequenceVerdict::Suspect: ++counters_.frames_suspect; return false;
    case SequenceVerdict::Rival: ++counters_.frames_rival; return false;
    case SequenceVerdict::Restart:
      ++counters_.capture_restarts;
      s.restartTracker();
      s.frames = 0;
      s.last_pass = frame.pass();
      break;
    case SequenceVerdict::Gap:
      ++counters_.gaps;
      counters_.frames_lost += seen.lost;
      break;
    default: break;
  }
  return true;
}

bool OnlineStage::loadMarkers(Session& s, const proto::MarkerFrame& frame) {
  const int values = static_cast<int>(s.xyz.size());
  if (frame.xyz_size() != values || !std::isfinite(frame.time_s())) {
    ++counters_.frames_unusable;  // disagrees with its SessionInfo (wrong marker count), or no usable time
    return false;
  }
  const int markers = values / 3;
  for (int i = 0; i < values; ++i) {
    const float v = frame.xyz(i);
    s.xyz[i] = std::isfinite(v) ? v : NAN;  // inf is no position: a missing sample
  }
  if (frame.missing_size() == markers)
    for (int k = 0; k < markers; ++k)
      if (frame.missing(k)) s.xyz[3 * k] = s.xyz[3 * k + 1] = s.xyz[3 * k + 2] = NAN;
  return true;
}

// A looping file jumps back to its first frame: a discontinuity of the recording, not of the
// walker, so the tracker starts afresh (the stride that straddled the seam is not reported).
void OnlineStage::restartOnNewPass(Session& s, const proto::MarkerFrame& frame) {
  s.pass_reset = frame.pass() != s.last_pass && s.frames > 0;
  if (s.pass_reset) {
    s.restartTracker();
    ++counters_.pass_resets;
  }
  s.last_pass = frame.pass();
}

void OnlineStage::fillPhaseState(Session& s, const proto::MarkerFrame& frame, const analysis::PhaseEstimate& e,
                                 std::int64_t received_ns, std::int64_t computed_ns) {
  proto::PhaseState& st = s.state;
  st.set_sequence(s.phase_sequence++);
  st.set_epoch(epoch_);
  st.set_frame(frame.frame());
  st.set_frame_sequence(frame.sequence());
  st.set_pass(frame.pass());
  st.set_time_s(frame.time_s());
  st.set_phase(e.phase);
  st.set_arc_length(e.arc);
  st.set_stride(s.sessionStride(e.stride_index));
  st.set_phase_rate_hz(e.stride_hz);
  st.set_cadence_steps_per_min(e.stride_hz * kStepsPerMinutePerStrideHz);
  st.set_distance(e.distance);
  st.set_confidence(e.confidence);
  st.set_status(wireStatus(e.status));
  const Eigen::VectorXd& y = s.tracker->aspace();
  st.mutable_aspace()->Resize(static_cast<int>(y.size()), 0.0);
  for (int k = 0; k < y.size(); ++k) st.set_aspace(k, s.tracker->postureValid() ? y[k] : NAN);
  st.set_frames_lost(s.sequence->lost);
  st.set_gaps(s.sequence->gaps);
  auto* lat = st.mutable_latency();
  lat->set_capture_ns(frame.capture_ns() ? frame.capture_ns() : frame.latency().capture_ns());
  lat->set_arrived_ns(frame.latency().arrived_ns());
  lat->set_received_ns(received_ns);
  lat->set_computed_ns(computed_ns);
}

void OnlineStage::onFrame(const proto::MarkerFrame& frame, std::int64_t received_ns) {
  ++counters_.frames_received;
  Session* found = trackedSessionOf(frame);
  if (!found) return;
  Session& s = *found;
  if (!acceptSequence(s, frame)) return;
  s.last_input_ns = received_ns;
  if (!loadMarkers(s, frame)) return;
  restartOnNewPass(s, frame);
  // The tracker's clock must increase: a looping file restarts its own clock every pass.
  const double offset = s.pass_duration_s * frame.pass();
  const analysis::PhaseEstimate& e = s.tracker->process(s.xyz.data(), frame.time_s() + offset);
  const std::int64_t computed_ns = MonotonicClock::nowNs();
  ++counters_.frames_processed;
  ++s.frames;
  if (s.phase_queued) flushOutputs();  // its PhaseState is reused below
  fillPhaseState(s, frame, e, received_ns, computed_ns);
  queuePhase(s);
  publishEvents(s, frame, received_ns);
}

void OnlineStage::queuePhase(Session& s) {
  outgoing_.push_back({&s, -1});
  s.phase_queued = true;
}

void OnlineStage::queueEvent(const proto::PhaseEvent& event) {
  if (events_queued_ == queued_events_.size()) queued_events_.emplace_back();
  // Events are rare (a few per stride); copying keeps the session's own message reusable.
  queued_events_[events_queued_] = event;
  outgoing_.push_back({nullptr, static_cast<int>(events_queued_)});
  ++events_queued_;
}

void OnlineStage::flushOutputs() {
  for (const Outgoing& out : outgoing_) {
    if (out.event < 0) {
      Session& s = *out.session;
      s.state.mutable_latency()->set_published_ns(MonotonicClock::nowNs());
      if (publisher_.publish(s.state)) ++counters_.phase_published;
      if (!s.phase_cache) s.phase_cache = &cache_.slot(s.phase_topic);
      s.phase_cache->assign(publisher_.lastPayload());  // the exact bytes sent, for late joiners
      s.phase_queued = false;
    } else {
      proto::PhaseEvent& ev = queued_events_[static_cast<std::size_t>(out.event)];
      ev.mutable_latency()->set_published_ns(MonotonicClock::nowNs());
      if (publisher_.publish(ev)) ++counters_.events_published;
    }
  }
  outgoing_.clear();
  events_queued_ = 0;
  holding_ = false;
}

void OnlineStage::sendEvent(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns, double time_s) {
  proto::PhaseEvent& ev = s.event;
  ev.set_sequence(s.event_sequence++);
  ev.set_epoch(epoch_);
  ev.set_frame(frame.frame());
  ev.set_frame_sequence(frame.sequence());
  ev.set_pass(frame.pass());
  ev.set_time_s(time_s);
  auto* lat = ev.mutable_latency();
  lat->set_capture_ns(frame.capture_ns());
  lat->set_arrived_ns(frame.latency().arrived_ns());
  lat->set_received_ns(received_ns);
  lat->set_computed_ns(s.state.latency().computed_ns());
  queueEvent(ev);
}

void OnlineStage::publishStageNotes(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns) {
  if (!s.conflict.empty()) {
    // Said live, on the session's own events: the status is unchanged (the first publisher is
    // still tracked), the reason names both runs.
    auto* k = s.event.mutable_tracking();
    k->set_from(s.last_status);
    k->set_to(s.last_status);
    k->set_reason(s.conflict);
    s.conflict.clear();
    sendEvent(s, frame, received_ns, frame.time_s());
  }
  if (s.pass_reset && s.last_status != proto::TRACKING_ACQUIRING) {
    auto* k = s.event.mutable_tracking();
    k->set_from(s.last_status);
    k->set_to(proto::TRACKING_ACQUIRING);
    k->set_reason("recording looped: tracking starts again");
    s.last_status = proto::TRACKING_ACQUIRING;
    sendEvent(s, frame, received_ns, frame.time_s());
  }
}

std::int64_t OnlineStage::publishTrackerEvents(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns) {
  const double offset = s.pass_duration_s * frame.pass();
  proto::PhaseEvent& ev = s.event;
  std::int64_t unmeasured_stride = -1;
  for (const PhaseTrackerEvent& e : s.tracker->events()) {
    const double t = e.time_s - offset;
    switch (e.kind) {
      case PhaseTrackerEvent::Kind::KeyFrame: {
        auto* k = ev.mutable_keyframe();
        k->set_index(static_cast<std::uint32_t>(e.keyframe));
        k->set_time_s(t);
        sendEvent(s, frame, received_ns, t);
        break;
      }
      case PhaseTrackerEvent::Kind::StrideCompleted: {
        // The first crossing since (re)acquisition ends a stride whose start was not seen: it
        // measures nothing, so nothing is reported; the stride it begins is the first measured one.
        if (!(e.stride_duration_s > 0)) {
          unmeasured_stride = e.stride_index;
          s.first_stride_pending = true;
          break;
        }
        auto* k = ev.mutable_stride();
        k->set_stride(s.sessionStride(e.stride_index));
        k->set_duration_s(e.stride_duration_s);
        k->set_cadence_steps_per_min(kStepsPerMinutePerStrideHz / e.stride_duration_s);
        k->set_start_time_s(t - e.stride_duration_s);
        k->set_first_after_acquisition(s.first_stride_pending);
        s.first_stride_pending = false;
        sendEvent(s, frame, received_ns, t);
        break;
      }
      case PhaseTrackerEvent::Kind::TrackingAcquired:
      case PhaseTrackerEvent::Kind::TrackingLost: {
        const proto::TrackingStatus to =
            e.kind == PhaseTrackerEvent::Kind::TrackingAcquired ? proto::TRACKING_LOCKED : proto::TRACKING_LOST;
        auto* k = ev.mutable_tracking();
        k->set_from(s.last_status);
        k->set_to(to);
        k->set_reason(to == proto::TRACKING_LOCKED ? "confident" : "confidence fell or gap too long");
        s.last_status = to;
        sendEvent(s, frame, received_ns, t);
        break;
      }
    }
  }
  return unmeasured_stride;
}

void OnlineStage::publishFootEvents(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns) {
  const double offset = s.pass_duration_s * frame.pass();
  for (const analysis::FootEvent& f : s.tracker->footEvents()) {
    auto* k = s.event.mutable_foot();
    k->set_foot(f.right ? proto::FOOT_RIGHT : proto::FOOT_LEFT);
    k->set_kind(f.kind == analysis::FootEvent::Kind::Strike ? proto::FOOT_STRIKE : proto::FOOT_OFF);
    k->set_time_s(f.time_s - offset);
    sendEvent(s, frame, received_ns, f.time_s - offset);
  }
}

void OnlineStage::publishStrideSummary(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns,
                                       std::int64_t unmeasured_stride) {
  if (!s.tracker->strideSummaryReady() || s.tracker->summaryStride() == unmeasured_stride) return;
  auto* k = s.event.mutable_summary();
  k->set_stride(s.sessionStride(s.tracker->summaryStride()));
  const Eigen::VectorXd& d = s.tracker->limbDeviation();
  k->mutable_limbs()->Reserve(static_cast<int>(d.size()));
  while (k->limbs_size() < d.size()) {
    const std::size_t l = static_cast<std::size_t>(k->limbs_size());
    k->add_limbs()->set_limb(model_->limb_names[l]);
  }
  for (int l = 0; l < d.size(); ++l) k->mutable_limbs(l)->set_deviation(d[l]);
  sendEvent(s, frame, received_ns, frame.time_s());
}

void OnlineStage::publishEvents(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns) {
  publishStageNotes(s, frame, received_ns);
  const std::int64_t unmeasured_stride = publishTrackerEvents(s, frame, received_ns);
  publishFootEvents(s, frame, received_ns);
  publishStrideSummary(s, frame, received_ns, unmeasured_stride);
}

void OnlineStage::handle(Envelope& envelope) {
  const std::int64_t received_ns = MonotonicClock::nowNs();
  if (auto* frame = std::get_if<proto::MarkerFrame>(&envelope.message)) onFrame(*frame, received_ns);
  else if (auto* info = std::get_if<proto::SessionInfo>(&envelope.message)) onSessionInfo(*info);
}

void OnlineStage::expireIdle(std::int64_t now_ns) {
  next_sweep_ns_ = now_ns + 1'000'000'000;
  if (!(options_.session_idle_s > 0)) return;
  const auto idle_ns = static_cast<std::int64_t>(options_.session_idle_s * 1e9);
  std::size_t expired = 0;
  char idle[32];
  std::snprintf(idle, sizeof idle, "%g", options_.session_idle_s);
  for (auto it = sessions_.begin(); it != sessions_.end();) {
    Session& s = *it->second;
    if (now_ns - s.last_input_ns <= idle_ns) {
      ++it;
      continue;
    }
    if (expired == 0) flushOutputs();  // queued outputs point at sessions
    if (++expired <= 10)  // named while few; a mass expiry is one more line below
      note("session " + s.name + " expired: no frame or SessionInfo for " + idle + " s (--session-idle)");
    cache_.eraseSession(s.name);
    sequences_.erase(s.name);
    if (options_.shard.sharded()) subscriber_.unsubscribe(Topic::prefix(TopicKind::Frames, s.name));
    it = sessions_.erase(it);
    ++counters_.sessions_expired;
  }
  if (expired == 0) return;
  if (expired > 10) note("and " + std::to_string(expired - 10) + " more sessions expired");
  session_index_ = StringIndex<Session>();  // rebuilt: expiry is rare, lookups are per frame
  for (auto& [name, session] : sessions_) session_index_.insert(&session->name, session.get());
}

int OnlineStage::poll(int timeout_ms) {
  if (last_snapshot_ns_ == 0) requestSnapshots();
  if (holding_) {  // held outputs must not wait past their deadline for input that may not come
    const std::int64_t left_ns = hold_deadline_ns_ - MonotonicClock::nowNs();
    timeout_ms = left_ns <= 0 ? 0 : std::min<int>(timeout_ms, static_cast<int>((left_ns + 999'999) / 1'000'000));
  }
  zmq::pollitem_t items[3] = {{subscriber_.socket().handle(), 0, ZMQ_POLLIN, 0},
                              {publisher_.socket().handle(), 0, ZMQ_POLLIN, 0},
                              {state_ ? state_->socket().handle() : nullptr, 0, ZMQ_POLLIN, 0}};
  try {
    zmq::poll(items, state_ ? 3 : 2, std::chrono::milliseconds(timeout_ms));
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return 0;
    throw;
  }
  const std::int64_t woke_ns = MonotonicClock::nowNs();
  if (items[0].revents & ZMQ_POLLIN) {
    if (woke_ns - rate_window_start_ns_ >= 100'000'000) {
      input_rate_hz_ = (counters_.frames_received - rate_window_frames_) * 1e9 / double(woke_ns - rate_window_start_ns_);
      rate_window_start_ns_ = woke_ns;
      rate_window_frames_ = counters_.frames_received;
    }
  }
  const bool heavy = input_rate_hz_ >= options_.heavy_load_hz;
  // Under heavy input, let frames gather for a moment before draining: one wake-up of this
  // thread (and of ZeroMQ's I/O thread) then serves many frames. Never at low rates, where it
  // would only add latency.
  if (options_.coalesce_us > 0 && heavy && (items[0].revents & ZMQ_POLLIN)) {
    const std::int64_t wake = last_drain_ns_ + std::int64_t(options_.coalesce_us) * 1000;
    if (wake > woke_ns) std::this_thread::sleep_for(std::chrono::nanoseconds(wake - woke_ns));
  }
  int handled = 0;
  // Drain what is queued (bounded, so state requests are answered under load too). Outputs go out
  // in bursts: when the input runs dry (under heavy load with hold_us: by the hold's deadline) or
  // publish_batch of them are waiting.
  const std::size_t batch = static_cast<std::size_t>(options_.publish_batch);
  for (int i = 0; i < kMaxMessagesPerDrain; ++i) {
    if (subscriber_.receive(envelope_, 0) != ReceiveStatus::Message) break;
    handle(envelope_);
    ++handled;
    if (outgoing_.size() >= batch) flushOutputs();
  }
  last_drain_ns_ = MonotonicClock::nowNs();
  if (!outgoing_.empty()) {
    if (options_.hold_us <= 0 || !heavy) {
      flushOutputs();
    } else {
      if (!holding_) {
        holding_ = true;
        hold_deadline_ns_ = woke_ns + std::int64_t(options_.hold_us) * 1000;
      }
      if (last_drain_ns_ >= hold_deadline_ns_) flushOutputs();
    }
  }
  if (MonotonicClock::nowNs() >= next_sweep_ns_) expireIdle(MonotonicClock::nowNs());
  // Only the sockets the poll saw ready: no extra syscall per wake-up under load.
  if (state_ && (items[2].revents & ZMQ_POLLIN)) handled += state_->serve(cache_, 0);
  if (items[1].revents & ZMQ_POLLIN) publisher_.pollSubscriptions(0);
  return handled;
}

void OnlineStage::run() {
  while (!ShutdownSignal::requested()) poll(100);
  flushOutputs();  // nothing processed is left unsent
}

std::vector<std::string> OnlineStage::sessionSummaries() const {
  std::vector<std::string> out;
  for (const auto& [name, s] : sessions_) {
    std::ostringstream line;
    line << name << ": ";
    if (!s->tracker) {
      line << (s->unusable.empty() ? "no SessionInfo" : s->unusable);
    } else {
      const SequenceStats* st = sequences_.stats(name);
      line << "marker set " << s->tracker->markerSetName() << ", " << s->frames << " frames, "
           << s->tracker->estimate().stride_index << " strides, lost " << (st ? st->lost : 0) << " in "
           << (st ? st->gaps : 0) << " gaps";
    }
    out.push_back(line.str());
  }
  return out;
}

}  // namespace aspace::stream
