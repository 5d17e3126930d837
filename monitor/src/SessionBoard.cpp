#include "aspace/monitor/SessionBoard.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <nlohmann/json.hpp>

#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/monitor/SideView.h"

namespace aspace::monitor {

using nlohmann::json;
using stream::SequenceVerdict;

namespace {

constexpr double kRadToDeg = 57.29577951308232;

/// Rounded to `digits` decimals (shorter JSON; the page shows at most that).
double rounded(double x, int digits = 3) {
  if (!std::isfinite(x)) return 0;
  const double scale = std::pow(10.0, digits);
  return std::round(x * scale) / scale;
}

json finiteOrNull(double x, int digits = 3) { return std::isfinite(x) ? json(rounded(x, digits)) : json(nullptr); }

const char* statusName(int status) {
  return status == 0 ? "no-phase" : stream::trackingStatusName(status);
}

}  // namespace

struct SessionBoard::Session {
  struct Summary {
    std::uint32_t stride = 0;
    std::vector<std::pair<std::string, double>> limbs;  // degrees
  };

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
  std::deque<Summary> summaries;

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

SessionBoard::Session& SessionBoard::session(std::string_view name) {
  if (auto it = index_.find(name); it != index_.end()) return *it->second;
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
  return *raw;
}

void SessionBoard::apply(const stream::Envelope& envelope, std::int64_t received_ns) {
  ++counters_.messages;
  Session& s = session(stream::sessionOf(envelope.message));
  auto accept = [&](stream::SequenceStats& stats, std::uint64_t epoch, std::uint64_t sequence, bool restarts_session) {
    const auto seen = stream::SequenceTracker::observe(stats, epoch, sequence);
    switch (seen.verdict) {
      case SequenceVerdict::Stale: ++counters_.stale; return false;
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
  json j = {{"seq", event_seq_ + 1}, {"session", s.name}, {"gen", s.generation}, {"frame", e.frame()},
            {"time_s", rounded(e.time_s())}};
  switch (e.kind_case()) {
    case proto::PhaseEvent::kKeyframe:
      j["type"] = "keyframe";
      j["keyframe"] = e.keyframe().index();
      j["time_s"] = rounded(e.keyframe().time_s());
      break;
    case proto::PhaseEvent::kStride:
      j["type"] = "stride";
      j["stride"] = e.stride().stride();
      j["duration_s"] = rounded(e.stride().duration_s());
      j["cadence"] = rounded(e.stride().cadence_steps_per_min(), 1);
      if (e.stride().duration_s() > 0) s.last_stride_s = e.stride().duration_s();
      break;
    case proto::PhaseEvent::kTracking:
      j["type"] = "tracking";
      j["from"] = stream::trackingStatusName(e.tracking().from());
      j["to"] = stream::trackingStatusName(e.tracking().to());
      j["reason"] = e.tracking().reason();
      break;
    case proto::PhaseEvent::kSummary: {
      j["type"] = "summary";
      j["stride"] = e.summary().stride();
      Session::Summary summary;
      summary.stride = e.summary().stride();
      json limbs = json::object();
      for (const auto& l : e.summary().limbs()) {
        summary.limbs.emplace_back(l.limb(), l.deviation() * kRadToDeg);
        limbs[l.limb()] = rounded(l.deviation() * kRadToDeg, 2);
      }
      j["limbs_deg"] = std::move(limbs);
      s.summaries.push_back(std::move(summary));
      if (static_cast<int>(s.summaries.size()) > limits_.summaries) s.summaries.pop_front();
      break;
    }
    default: j["type"] = "event"; break;  // a kind this build does not know (a newer minor)
  }
  s.events.push_back({++event_seq_, ++s.event_number, std::make_shared<const std::string>(j.dump())});
  if (static_cast<int>(s.events.size()) > limits_.events) s.events.pop_front();
  ++s.event_changes;
}

std::string SessionBoard::rowJson(const Session& s, std::int64_t now_ns) const {
  const bool silent = now_ns - s.last_message_ns > static_cast<std::int64_t>(limits_.silent_after_s * 1e9);
  std::vector<std::int32_t> lags(s.lag_us.begin(), s.lag_us.begin() + s.lag_filled);
  auto pct = [&lags](double q) -> json {
    if (lags.empty()) return nullptr;
    const auto k = std::min(lags.size() - 1, static_cast<std::size_t>(q * static_cast<double>(lags.size())));
    std::nth_element(lags.begin(), lags.begin() + static_cast<std::ptrdiff_t>(k), lags.end());
    return rounded(lags[k] / 1000.0, 2);
  };
  const json p50 = pct(0.5), p99 = pct(0.99);
  json problems = json::array();
  const std::string status = silent ? "silent" : statusName(s.status);
  if (silent || s.status == proto::TRACKING_LOST || s.status == proto::TRACKING_COASTING) problems.push_back(status);
  if (s.missing_now > 0) problems.push_back("markers");
  if (s.last_loss_ns > 0 && now_ns - s.last_loss_ns < 10'000'000'000) problems.push_back("frames lost");
  if (p99.is_number() && p99.get<double>() > 100) problems.push_back("lag");
  if (s.has_info && !s.bound) problems.push_back("marker set");
  json j = {{"session", s.name},
            {"index", s.index},
            {"gen", s.generation},
            {"status", status},
            {"phase", s.has_phase ? json(rounded(s.phase)) : json(nullptr)},
            {"stride", s.has_phase ? json(s.stride) : json(nullptr)},
            {"cadence", s.has_phase ? json(rounded(s.cadence, 1)) : json(nullptr)},
            {"last_stride_s", s.last_stride_s > 0 ? json(rounded(s.last_stride_s)) : json(nullptr)},
            {"confidence", s.has_phase ? json(rounded(s.confidence)) : json(nullptr)},
            {"lag_p50_ms", p50},
            {"lag_p99_ms", p99},
            {"frames_lost", s.frames_lost},
            {"bus_lost", s.bus_lost},
            {"markers", s.markers},
            {"missing", s.missing_now},
            {"frames", s.frames},
            {"restarts", s.restarts},
            {"source", s.source},
            {"marker_set", s.binding_set},
            {"age_s", s.last_message_ns > 0 ? rounded((now_ns - s.last_message_ns) / 1e9, 1) : 0.0},
            {"problems", std::move(problems)}};
  return j.dump();
}

std::string SessionBoard::detailJson(Session& s, std::int64_t now_ns) {
  json j = {{"session", s.name}, {"gen", s.generation}, {"labels", s.labels}, {"marker_set", s.binding_set},
            {"status", statusName(s.status)}, {"frame", s.frame}};
  if (s.has_phase) {
    j["phase"] = rounded(s.phase);
    j["stride"] = s.stride;
    j["confidence"] = rounded(s.confidence);
    j["cadence"] = rounded(s.cadence, 1);
    j["distance"] = rounded(s.distance);
    j["phase_rate_hz"] = rounded(s.phase_rate);
    j["time_s"] = rounded(s.time_s);
    // The latency ledger of the latest phase state, microseconds per hop (monotonic clock, one host).
    const auto& l = s.latency;
    auto hop = [](std::int64_t a, std::int64_t b) -> json { return a > 0 && b > 0 ? json((b - a) / 1000) : json(nullptr); };
    j["ledger_us"] = {{"capture_to_online", hop(l.capture_ns(), l.received_ns())},
                      {"online_compute", hop(l.received_ns(), l.computed_ns())},
                      {"online_to_bus", hop(l.computed_ns(), l.published_ns())},
                      {"bus_to_monitor", hop(l.published_ns(), s.phase_received_ns)},
                      {"monitor_to_tick", hop(s.phase_received_ns, now_ns)}};
  }
  // Per-marker dropout over the last frames (fraction missing), and the frame's stick figure.
  json dropout = json::array();
  for (int k = 0; k < s.markers; ++k)
    dropout.push_back(s.dropout_filled ? rounded(double(s.dropout_count[static_cast<std::size_t>(k)]) / s.dropout_filled, 2) : 0.0);
  j["dropout"] = std::move(dropout);
  j["dropout_window_s"] = s.rate_hz > 0 ? rounded(s.dropout_filled / s.rate_hz, 1) : 0.0;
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
      json markers = json::array(), missing = json::array(), jpos = json::array();
      for (std::size_t k = 0; k < n; ++k) {
        const float* src = s.missing[k] ? &s.last_seen[3 * k] : &s.xyz[3 * k];
        if (!std::isfinite(src[0])) {
          markers.push_back(nullptr);
        } else {
          const Eigen::Vector2d q = view.project(Eigen::Vector3d(src[0], src[1], src[2]));
          markers.push_back({rounded(q.x()), rounded(q.y())});
        }
        if (s.missing[k]) missing.push_back(k);
      }
      for (int k = 0; k < analysis::kJointCount; ++k) {
        if (!joints.isValid(k)) {
          jpos.push_back(nullptr);
          continue;
        }
        const Eigen::Vector2d q = view.project(joints.position.col(k));
        jpos.push_back({rounded(q.x()), rounded(q.y())});
      }
      j["figure"] = {{"markers", std::move(markers)}, {"missing", std::move(missing)}, {"joints", std::move(jpos)},
                     {"up", std::string(1, s.up->letter())}};
    }
  }
  json summaries = json::array();
  for (const auto& sum : s.summaries) {
    json limbs = json::object();
    for (const auto& [limb, deg] : sum.limbs) limbs[limb] = rounded(deg, 2);
    summaries.push_back({{"stride", sum.stride}, {"limbs_deg", std::move(limbs)}});
  }
  j["summaries"] = std::move(summaries);
  return j.dump();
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
