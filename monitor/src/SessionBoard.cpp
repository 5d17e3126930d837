#include "aspace/monitor/SessionBoard.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "aspace/analysis/AngleUnits.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/monitor/JsonWriter.h"
#include "aspace/monitor/SideView.h"

namespace aspace::monitor {

using stream::SequenceVerdict;

namespace {

constexpr double kRadToDeg = analysis::kDegreesPerRadian;

const char* statusName(int status) {
  return status == 0 ? "no-phase" : stream::trackingStatusName(status);
}

}  // namespace

struct SessionBoard::Session {
  std::string name;
  SharedText name_text;
  std::size_t index = 0;
  std::uint64_t generation = 1;
  stream::SequenceStats* frames_seq = nullptr;
  stream::SequenceStats* phase_seq = nullptr;
  stream::SequenceStats* events_seq = nullptr;

  // SessionInfo
  bool has_info = false;
  std::vector<std::string> labels;
  SharedText labels_json;   // written once per label set, sent to a page once per set
  std::uint64_t labels_version = 0;
  std::string source, subject, marker_set, up_axis_text;
  double rate_hz = 0;
  bool looping = false;
  bool bound = false;  // labels give joints
  analysis::MarkerSetBinding binding;
  std::string binding_set;
  std::optional<analysis::UpAxis> up;

  // frames/<s>
  std::uint64_t frames = 0;
  std::uint32_t frame = 0;
  int markers = 0;
  int missing_now = 0;
  std::vector<float> xyz, last_seen;
  std::vector<std::uint8_t> missing;
  std::vector<std::uint8_t> dropout_ring;  // dropout_frames x markers
  std::vector<std::uint16_t> dropout_count;
  int dropout_pos = 0, dropout_filled = 0;

  // phase/<s>
  bool has_phase = false;
  double phase = 0, cadence = 0, confidence = 0, distance = 0, time_s = 0, phase_rate = 0;
  std::uint32_t stride = 0;
  int status = 0;
  std::uint64_t frames_lost = 0, input_gaps = 0;  // as the online stage counts its input
  proto::LatencyRecord latency;
  std::int64_t phase_received_ns = 0;
  std::vector<std::int32_t> lag_us;  // ring of capture -> monitor
  int lag_pos = 0, lag_filled = 0;
  std::deque<TrailPoint> trail;
  std::uint64_t trail_seq = 0;

  // events/<s>
  std::deque<EventEntry> events;
  std::uint64_t event_number = 0;
  double last_stride_s = 0;
  std::uint64_t summaries = 0;  // stride summaries received (their deviations travel in the events)

  std::int64_t last_message_ns = 0;
  std::int64_t last_loss_ns = 0;  // when frames were last lost (online input or our subscription)
  std::uint64_t bus_lost = 0;     // messages of this session our subscription missed
  std::uint64_t restarts = 0;

  // Change tracking: `changes` bumps on every accepted message; each cached piece remembers the
  // value it was built at.
  std::uint64_t changes = 0, event_changes = 0, trail_changes = 0;
  std::uint64_t row_built_at = ~0ull, detail_built_at = ~0ull, events_built_at = ~0ull, trail_built_at = ~0ull;
  std::int64_t row_built_ns = 0;
  bool row_silent = false;
  std::uint64_t row_version = 0, detail_version = 0;
  SharedText row, detail;
  std::shared_ptr<const std::vector<EventEntry>> events_cache;
  std::shared_ptr<const std::vector<TrailPoint>> trail_cache;
};

SessionBoard::SessionBoard(BoardLimits limits) : limits_(limits) {}
SessionBoard::~SessionBoard() = default;

std::vector<std::string> SessionBoard::names() const {
  std::vector<std::string> out;
  for (const auto& s : sessions_) out.push_back(s->name);
  return out;
}

SessionBoard::Session* SessionBoard::session(std::string_view name) {
  if (auto it = index_.find(name); it != index_.end()) return it->second;
  if (sessions_.size() >= limits_.max_sessions) return nullptr;
  auto s = std::make_unique<Session>();
  s->name = std::string(name);
  s->name_text = std::make_shared<const std::string>(s->name);
  s->index = sessions_.size();
  s->frames_seq = &sequences_.stream("frames/" + s->name);
  s->phase_seq = &sequences_.stream("phase/" + s->name);
  s->events_seq = &sequences_.stream("events/" + s->name);
  s->lag_us.assign(static_cast<std::size_t>(limits_.lag_samples), 0);
  Session* raw = s.get();
  sessions_.push_back(std::move(s));
  index_.emplace(raw->name, raw);
  ++counters_.sessions;
  return raw;
}

void SessionBoard::apply(const stream::Envelope& envelope, std::int64_t received_ns) {
  ++counters_.messages;
  Session* found = session(stream::sessionOf(envelope.message));
  if (!found) {
    ++counters_.sessions_refused;
    return;
  }
  Session& s = *found;
  auto accept = [&](stream::SequenceStats& stats, std::uint64_t epoch, std::uint64_t sequence, bool restarts_session) {
    const auto seen = stream::SequenceTracker::observe(stats, epoch, sequence);
    switch (seen.verdict) {
      case SequenceVerdict::Stale: ++counters_.stale; return false;
      case SequenceVerdict::Suspect: ++counters_.suspect; return false;
      case SequenceVerdict::Rival: ++counters_.rival; return false;
      case SequenceVerdict::Restart:
        ++counters_.restarts;
        ++s.restarts;
        if (restarts_session) restart(s);
        break;
      case SequenceVerdict::Gap:
        ++counters_.gaps;
        counters_.lost += seen.lost;
        s.bus_lost += seen.lost;
        s.last_loss_ns = received_ns;
        break;
      default: break;
    }
    return true;
  };
  if (auto* info = std::get_if<proto::SessionInfo>(&envelope.message)) {
    onInfo(s, *info);
  } else if (auto* f = std::get_if<proto::MarkerFrame>(&envelope.message)) {
    if (!accept(*s.frames_seq, f->epoch(), f->sequence(), true)) return;
    onFrame(s, *f, received_ns);
  } else if (auto* p = std::get_if<proto::PhaseState>(&envelope.message)) {
    if (!accept(*s.phase_seq, p->epoch(), p->sequence(), false)) return;
    onPhase(s, *p, received_ns);
  } else if (auto* e = std::get_if<proto::PhaseEvent>(&envelope.message)) {
    if (!accept(*s.events_seq, e->epoch(), e->sequence(), false)) return;
    onEvent(s, *e);
  }
  // Silence is about data: a capture that only repeats its SessionInfo (a device unplugged) is silent.
  if (envelope.topic.kind != stream::TopicKind::Session) s.last_message_ns = received_ns;
  ++s.changes;
}

void SessionBoard::restart(Session& s) {
  ++s.generation;
  s.frames = 0;
  s.trail.clear();
  s.trail_seq = 0;
  ++s.trail_changes;
  s.dropout_pos = s.dropout_filled = 0;
  std::fill(s.dropout_count.begin(), s.dropout_count.end(), 0);
  s.lag_pos = s.lag_filled = 0;
  s.has_phase = false;
  s.status = 0;
}

void SessionBoard::onInfo(Session& s, const proto::SessionInfo& info) {
  const bool same_labels = s.has_info && static_cast<int>(s.labels.size()) == info.labels_size() &&
                           std::equal(s.labels.begin(), s.labels.end(), info.labels().begin());
  s.has_info = true;
  s.source = info.source_name();
  s.subject = info.subject();
  s.marker_set = info.marker_set();
  s.up_axis_text = info.up_axis();
  s.rate_hz = info.rate_hz();
  s.looping = info.looping();
  if (same_labels) return;
  s.labels.assign(info.labels().begin(), info.labels().end());
  s.markers = static_cast<int>(s.labels.size());
  std::string text;
  JsonWriter labels(text);
  labels.beginArray();
  for (const auto& l : s.labels) labels.string(l);
  labels.endArray();
  s.labels_json = std::make_shared<const std::string>(std::move(text));
  ++s.labels_version;
  const auto n = static_cast<std::size_t>(s.markers);
  s.xyz.assign(3 * n, NAN);
  s.last_seen.assign(3 * n, NAN);
  s.missing.assign(n, 1);
  s.dropout_ring.assign(static_cast<std::size_t>(limits_.dropout_frames) * n, 0);
  s.dropout_count.assign(n, 0);
  s.dropout_pos = s.dropout_filled = 0;
  analysis::MarkerSetChoice choice = analysis::MarkerSetCatalog::choose(s.labels);
  s.bound = choice.set != nullptr;
  s.binding = std::move(choice.binding);
  s.binding_set = s.bound ? s.binding.setName() : std::string();
  s.up = s.up_axis_text.empty() ? std::nullopt : analysis::UpAxis::declared(s.up_axis_text[0]);
}

void SessionBoard::onFrame(Session& s, const proto::MarkerFrame& f, std::int64_t received_ns) {
  ++s.frames;
  s.frame = f.frame();
  if (!s.has_info || f.missing_size() != s.markers || f.xyz_size() != 3 * s.markers) return;  // labels unknown yet
  const auto n = static_cast<std::size_t>(s.markers);
  int missing = 0;
  std::uint8_t* ring = s.dropout_ring.data() + static_cast<std::size_t>(s.dropout_pos) * n;
  const bool full = s.dropout_filled == limits_.dropout_frames;
  for (std::size_t k = 0; k < n; ++k) {
    const bool m = f.missing(static_cast<int>(k)) || !std::isfinite(f.xyz(static_cast<int>(3 * k)));
    s.missing[k] = m;
    missing += m;
    if (full) s.dropout_count[k] -= ring[k];
    ring[k] = m;
    s.dropout_count[k] += m;
    for (int c = 0; c < 3; ++c) {
      const float v = f.xyz(static_cast<int>(3 * k) + c);
      s.xyz[3 * k + c] = v;
      if (!m) s.last_seen[3 * k + c] = v;
    }
  }
  s.missing_now = missing;
  s.dropout_pos = (s.dropout_pos + 1) % limits_.dropout_frames;
  if (!full) ++s.dropout_filled;
  (void)received_ns;
}

void SessionBoard::onPhase(Session& s, const proto::PhaseState& p, std::int64_t received_ns) {
  s.has_phase = true;
  s.phase = p.phase();
  s.cadence = p.cadence_steps_per_min();
  s.confidence = p.confidence();
  s.distance = p.distance();
  s.time_s = p.time_s();
  s.phase_rate = p.phase_rate_hz();
  s.stride = p.stride();
  s.status = p.status();
  if (p.frames_lost() > s.frames_lost) s.last_loss_ns = received_ns;
  s.frames_lost = p.frames_lost();
  s.input_gaps = p.gaps();
  s.latency = p.latency();
  s.phase_received_ns = received_ns;
  if (p.latency().capture_ns() > 0) {
    const auto lag = (received_ns - p.latency().capture_ns()) / 1000;
    s.lag_us[static_cast<std::size_t>(s.lag_pos)] = static_cast<std::int32_t>(std::clamp<std::int64_t>(lag, 0, INT32_MAX));
    s.lag_pos = (s.lag_pos + 1) % limits_.lag_samples;
    s.lag_filled = std::min(s.lag_filled + 1, limits_.lag_samples);
  }
  TrailPoint point;
  point.seq = ++s.trail_seq;
  point.phase = static_cast<float>(p.phase());
  for (int k = 0; k < 3; ++k) point.a[k] = k < p.aspace_size() ? static_cast<float>(p.aspace(k)) : 0.f;
  point.status = static_cast<std::uint8_t>(p.status());
  s.trail.push_back(point);
  if (static_cast<int>(s.trail.size()) > limits_.trail) s.trail.pop_front();
  ++s.trail_changes;
}

void SessionBoard::onEvent(Session& s, const proto::PhaseEvent& e) {
  ++counters_.events;
  std::string text;
  JsonWriter j(text);
  j.beginObject().member("seq", event_seq_ + 1);
  j.key("session").string(s.name).member("gen", s.generation).member("frame", e.frame());
  j.key("time_s").number(e.kind_case() == proto::PhaseEvent::kKeyframe ? e.keyframe().time_s() : e.time_s());
  switch (e.kind_case()) {
    case proto::PhaseEvent::kKeyframe:
      j.key("type").string("keyframe").member("keyframe", e.keyframe().index());
      break;
    case proto::PhaseEvent::kStride:
      j.key("type").string("stride").member("stride", e.stride().stride());
      j.key("duration_s").number(e.stride().duration_s());
      j.key("cadence").number(e.stride().cadence_steps_per_min(), 1);
      if (e.stride().duration_s() > 0) s.last_stride_s = e.stride().duration_s();
      break;
    case proto::PhaseEvent::kTracking:
      j.key("type").string("tracking");
      j.key("from").string(stream::trackingStatusName(e.tracking().from()));
      j.key("to").string(stream::trackingStatusName(e.tracking().to()));
      j.key("reason").string(e.tracking().reason());
      break;
    case proto::PhaseEvent::kSummary: {
      j.key("type").string("summary").member("stride", e.summary().stride());
      j.key("limbs_deg").beginObject();
      for (const auto& l : e.summary().limbs()) j.key(l.limb()).number(l.deviation() * kRadToDeg, 2);
      j.endObject();
      ++s.summaries;
      break;
    }
    case proto::PhaseEvent::kFoot: {  // wire 1.1: a detected foot strike or foot off
      const proto::FootEvent& f = e.foot();
      j.key("type").string("foot");
      j.key("foot").string(f.foot() == proto::FOOT_LEFT ? "left" : f.foot() == proto::FOOT_RIGHT ? "right" : "unknown");
      j.key("kind").string(f.kind() == proto::FOOT_OFF ? "off" : f.kind() == proto::FOOT_STRIKE ? "strike" : "unknown");
      j.key("foot_time_s").number(f.time_s());
      break;
    }
    default: j.key("type").string("event"); break;  // a kind this build does not know (a newer minor)
  }
  j.endObject();
  s.events.push_back({++event_seq_, ++s.event_number, std::make_shared<const std::string>(std::move(text))});
  if (static_cast<int>(s.events.size()) > limits_.events) s.events.pop_front();
  ++s.event_changes;
}

std::string SessionBoard::rowJson(const Session& s, std::int64_t now_ns) {
  const bool silent = now_ns - s.last_message_ns > static_cast<std::int64_t>(limits_.silent_after_s * 1e9);
  lag_scratch_.assign(s.lag_us.begin(), s.lag_us.begin() + s.lag_filled);
  auto pct = [this](double q) -> double {
    if (lag_scratch_.empty()) return NAN;
    const auto k = std::min(lag_scratch_.size() - 1, static_cast<std::size_t>(q * static_cast<double>(lag_scratch_.size())));
    std::nth_element(lag_scratch_.begin(), lag_scratch_.begin() + static_cast<std::ptrdiff_t>(k), lag_scratch_.end());
    return lag_scratch_[k] / 1000.0;
  };
  const double p50 = pct(0.5), p99 = pct(0.99);
  const char* status = silent ? "silent" : statusName(s.status);
  const double nan = NAN;
  std::string text;
  text.reserve(512);
  JsonWriter j(text);
  j.beginObject();
  j.key("session").string(s.name).member("index", s.index).member("gen", s.generation).key("status").string(status);
  j.key("phase").number(s.has_phase ? s.phase : nan);
  if (s.has_phase) j.member("stride", s.stride);
  else j.key("stride").null();
  j.key("cadence").number(s.has_phase ? s.cadence : nan, 1);
  j.key("last_stride_s").number(s.last_stride_s > 0 ? s.last_stride_s : nan);
  j.key("confidence").number(s.has_phase ? s.confidence : nan);
  j.key("lag_p50_ms").number(p50, 2).key("lag_p99_ms").number(p99, 2);
  j.member("frames_lost", s.frames_lost).member("bus_lost", s.bus_lost).member("markers", s.markers);
  j.member("missing", s.missing_now).member("frames", s.frames).member("restarts", s.restarts);
  j.key("source").string(s.source).key("marker_set").string(s.binding_set);
  j.key("age_s").number(s.last_message_ns > 0 ? (now_ns - s.last_message_ns) / 1e9 : 0.0, 1);
  j.key("problems").beginArray();
  if (silent || s.status == proto::TRACKING_LOST || s.status == proto::TRACKING_COASTING) j.string(status);
  if (s.missing_now > 0) j.string("markers");
  if (s.last_loss_ns > 0 && now_ns - s.last_loss_ns < 10'000'000'000) j.string("frames lost");
  if (p99 > 100) j.string("lag");
  if (s.has_info && !s.bound) j.string("marker set");
  j.endArray().endObject();
  return text;
}

std::string SessionBoard::detailJson(Session& s, std::int64_t now_ns) {
  std::string text;
  text.reserve(2048);
  JsonWriter j(text);
  j.beginObject();
  j.key("session").string(s.name).member("gen", s.generation);
  j.key("marker_set").string(s.binding_set).key("status").string(statusName(s.status)).member("frame", s.frame);
  if (s.has_phase) {
    j.key("phase").number(s.phase).member("stride", s.stride).key("confidence").number(s.confidence);
    j.key("cadence").number(s.cadence, 1).key("distance").number(s.distance);
    j.key("phase_rate_hz").number(s.phase_rate).key("time_s").number(s.time_s);
    // The latency ledger of the latest phase state, microseconds per hop (monotonic clock, one host).
    const auto& l = s.latency;
    auto hop = [&j](const char* name, std::int64_t a, std::int64_t b) {
      j.key(name);
      if (a > 0 && b > 0) j.integer((b - a) / 1000);
      else j.null();
    };
    j.key("ledger_us").beginObject();
    hop("capture_to_online", l.capture_ns(), l.received_ns());
    hop("online_compute", l.received_ns(), l.computed_ns());
    hop("online_to_bus", l.computed_ns(), l.published_ns());
    hop("bus_to_monitor", l.published_ns(), s.phase_received_ns);
    hop("monitor_to_tick", s.phase_received_ns, now_ns);
    j.endObject();
  }
  // Per-marker dropout over the last frames (fraction missing), and the frame's stick figure.
  j.key("dropout").beginArray();
  for (int k = 0; k < s.markers; ++k)
    j.number(s.dropout_filled ? double(s.dropout_count[static_cast<std::size_t>(k)]) / s.dropout_filled : 0.0, 2);
  j.endArray();
  j.key("dropout_window_s").number(s.rate_hz > 0 ? s.dropout_filled / s.rate_hz : 0.0, 1);
  if (s.has_info && s.frames > 0) {
    const auto n = static_cast<std::size_t>(s.markers);
    scratch_xyz_.resize(3 * n);
    for (std::size_t k = 0; k < 3 * n; ++k) scratch_xyz_[k] = s.xyz[k];
    analysis::JointFrame joints;
    joints.position.setConstant(NAN);
    joints.valid = 0;
    if (s.bound) s.binding.computeJoints(scratch_xyz_.data(), joints);
    if (!s.up && s.bound)
      if (auto v = analysis::UpAxisRule::headAboveFeet(joints)) s.up = analysis::UpAxisRule::fromVector(*v);
    SideView view;
    if (s.up && view.fit(joints, *s.up)) {
      // Centimetres: a stick figure 170 pixels high shows 1.4 cm per pixel.
      auto point = [&j](const Eigen::Vector2d& q) { j.beginArray().number(q.x(), 2).number(q.y(), 2).endArray(); };
      j.key("figure").beginObject().key("markers").beginArray();
      for (std::size_t k = 0; k < n; ++k) {
        const float* src = s.missing[k] ? &s.last_seen[3 * k] : &s.xyz[3 * k];
        if (!std::isfinite(src[0])) j.null();
        else point(view.project(Eigen::Vector3d(src[0], src[1], src[2])));
      }
      j.endArray().key("missing").beginArray();
      for (std::size_t k = 0; k < n; ++k)
        if (s.missing[k]) j.unsignedInteger(k);
      j.endArray().key("joints").beginArray();
      for (int k = 0; k < analysis::kJointCount; ++k) {
        if (joints.isValid(k)) point(view.project(joints.position.col(k)));
        else j.null();
      }
      const char up[2] = {s.up->letter(), 0};
      j.endArray().key("up").string(up).endObject();
    }
  }
  // The strides' per-limb deviation travels once, in its summary event, not in every detail.
  j.key("summaries").unsignedInteger(s.summaries);
  j.endObject();
  return text;
}

std::shared_ptr<const BoardSnapshot> SessionBoard::snapshot(std::int64_t now_ns,
                                                            const std::set<std::string, std::less<>>& watched,
                                                            SharedText stats) {
  auto out = std::make_shared<BoardSnapshot>();
  out->tick = ++tick_;
  out->built_ns = now_ns;
  out->stats = std::move(stats);
  out->sessions.reserve(sessions_.size());
  const auto interval_ns = static_cast<std::int64_t>(limits_.overview_interval_s * 1e9);
  const auto silent_ns = static_cast<std::int64_t>(limits_.silent_after_s * 1e9);
  for (auto& owned : sessions_) {
    Session& s = *owned;
    const bool silent = now_ns - s.last_message_ns > silent_ns;
    const bool due = now_ns - s.row_built_ns >= interval_ns;
    if (!s.row || (due && (s.changes != s.row_built_at || silent != s.row_silent))) {
      s.row = std::make_shared<const std::string>(rowJson(s, now_ns));
      s.row_built_at = s.changes;
      s.row_built_ns = now_ns;
      s.row_silent = silent;
      ++s.row_version;
    }
    SessionSlice slice;
    slice.name = s.name_text;
    slice.generation = s.generation;
    slice.row_version = s.row_version;
    slice.row = s.row;
    if (watched.contains(s.name)) {
      slice.watched = true;
      if (!s.detail || s.changes != s.detail_built_at) {
        s.detail = std::make_shared<const std::string>(detailJson(s, now_ns));
        s.detail_built_at = s.changes;
        ++s.detail_version;
      }
      if (!s.events_cache || s.event_changes != s.events_built_at) {
        s.events_cache = std::make_shared<const std::vector<EventEntry>>(s.events.begin(), s.events.end());
        s.events_built_at = s.event_changes;
      }
      if (!s.trail_cache || s.trail_changes != s.trail_built_at) {
        s.trail_cache = std::make_shared<const std::vector<TrailPoint>>(s.trail.begin(), s.trail.end());
        s.trail_built_at = s.trail_changes;
      }
      slice.labels_version = s.labels_version;
      slice.labels = s.labels_json;
      slice.detail_version = s.detail_version;
      slice.detail = s.detail;
      slice.events = s.events_cache;
      slice.trail = s.trail_cache;
    }
    out->sessions.push_back(std::move(slice));
  }
  return out;
}

}  // namespace aspace::monitor
