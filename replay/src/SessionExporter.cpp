#include "aspace/replay/SessionExporter.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>

#include "aspace/analysis/TrialAnalyser.h"
#include "aspace/replay/CsvTable.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::replay {

namespace {

template <class Visit>
void forEachMessage(const SessionFile& file, Visit&& visit) {
  stream::WireCodec codec;
  stream::Envelope envelope;
  file.forEach(SessionFile::kFirstRecord, [&](const RecordView& r) {
    if (r.type != RecordType::Message) return true;
    std::string_view topic, payload;
    if (SessionFile::splitMessage(r.body, topic, payload) &&
        codec.decode(topic, payload, envelope) == stream::DecodeStatus::Ok)
      visit(r, envelope);
    return true;
  });
}

std::string schemaText(const proto::SchemaVersion& v) { return std::to_string(v.major()) + "." + std::to_string(v.minor()); }

constexpr double kSameEventS = 1e-3;  // events of one label and context closer than this are one

// --- the events of one pass ------------------------------------------------------------------------

/// Key-frames, stride starts and foot events of `pass`, on the pass's clock, inside its frames,
/// sorted, each once.
PassEvents passEvents(const RecordedSession& s, const RecordedSession::Pass& pass, const acquisition::Recording& rec) {
  PassEvents out;
  const double offset = s.clockOffset(pass);
  std::vector<acquisition::RecordingEvent> all;
  std::vector<double> crossings;  // stride boundaries (right foot strikes as tracked), recording clock
  std::size_t wire_foot_events = 0;
  for (const auto& e : s.events()) {
    const auto& m = e.message;
    if (!m.has_keyframe() && !m.has_stride() && !m.has_foot()) continue;
    if (e.frame == RecordedSession::npos) {
      ++out.unmatched;
      continue;
    }
    if (e.frame < pass.first || e.frame > pass.last) continue;
    if (m.has_keyframe()) {
      const std::uint32_t n = m.keyframe().index() + 1;
      all.push_back({"Keyframe " + std::to_string(n), "General", m.keyframe().time_s() - offset,
                     "key-frame " + std::to_string(n) + " of the p-action passed (KeyframePassed.index " +
                         std::to_string(n - 1) + ")",
                     ""});
      ++out.keyframes;
    } else if (m.has_foot()) {  // wire 1.1: the online stage's own foot strikes and foot offs
      const bool off = m.foot().kind() == proto::FOOT_OFF, left = m.foot().foot() == proto::FOOT_LEFT;
      all.push_back({off ? "Foot Off" : "Foot Strike", left ? "Left" : "Right", m.foot().time_s() - offset,
                     std::string(off ? "foot off" : "foot strike") + " as the online stage detected it (FootEvent)", ""});
      ++out.foot_events;
      ++wire_foot_events;
    } else if (m.stride().duration_s() > 0) {  // 1.0 recordings also hold unmeasured (zero) strides
      crossings.push_back(m.stride().start_time_s());
      crossings.push_back(m.time_s());
    }
  }
  std::sort(crossings.begin(), crossings.end());
  for (std::size_t i = 0; i < crossings.size(); ++i) {
    if (i > 0 && crossings[i] - crossings[i - 1] < kSameEventS) continue;  // the end of one stride starts the next
    all.push_back({"Stride Start", "Right", crossings[i] - offset,
                   "right foot strike as the online tracker placed it (phase 0; StrideCompleted)", ""});
    ++out.stride_starts;
  }
  if (wire_foot_events > 0) out.foot_source = "wire";
  // Without foot events on the wire (recordings before 1.1): foot strikes detected from the recorded
  // markers by the heel-peak rule the tracker observes (Zeni: heel farthest in front of the pelvis).
  if (wire_foot_events == 0) {
    analysis::TrialAnalyser::Options options;
    options.rate_hz = rec.rate();
    options.declared_up_axis = rec.declared_up_axis;
    try {
      const auto trial = analysis::TrialAnalyser(options).analyse(rec.markers, rec.timeOfRow(0), {});
      for (const auto& strike : trial.detected_strikes) {
        all.push_back({"Foot Strike", strike.right ? "Right" : "Left", strike.time_s,
                       "heel farthest in front of the pelvis (Zeni), detected from the recorded markers", ""});
        ++out.foot_events;
      }
      if (!trial.detected_strikes.empty()) out.foot_source = "markers";
      else if (!trial.marker_set.set) out.foot_note = "no marker set preset fits the labels";
    } catch (const std::exception& e) {
      out.foot_note = e.what();  // the other events are still exported
    }
  }

  const double first = rec.timeOfRow(0), last = rec.timeOfRow(rec.frameCount() - 1);
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  for (auto& e : all) {
    if (!(e.time_s >= first - 1e-9 && e.time_s <= last + 1e-9)) {
      ++out.outside_range;
      continue;
    }
    const bool repeated = std::any_of(out.events.rbegin(), out.events.rend(), [&](const auto& o) {
      return e.time_s - o.time_s < kSameEventS && o.label == e.label && o.context == e.context;
    });
    if (repeated) {
      ++out.duplicates;
      continue;
    }
    out.events.push_back(std::move(e));
  }
  return out;
}

}  // namespace

std::string SessionExporter::defaultSession() const {
  std::vector<std::string> with_frames;
  for (const auto& [name, c] : file_.statistics().sessions())
    if (c.frames > 0) with_frames.push_back(name);
  if (with_frames.size() == 1) return with_frames[0];
  std::string list;
  for (const auto& n : with_frames) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument(file_.path() + ": " + (with_frames.empty() ? std::string("no marker frames recorded")
                                                                          : "several sessions (" + list + "); choose one with --session"));
}

std::vector<RecordedSession::Pass> SessionExporter::passesToExport(const RecordedSession& session,
                                                                    std::optional<std::uint32_t> pass) {
  if (pass) return {session.pass(*pass)};
  return session.passes();
}

acquisition::Recording SessionExporter::recording(const RecordedSession& s, const RecordedSession::Pass& pass,
                                                  PassEvents* events) const {
  const proto::SessionInfo& info = s.info();
  const int markers = info.labels_size();
  const std::size_t rows = s.rowCount(pass, kMaxRows);
  const proto::MarkerFrame& first = s.frames()[pass.first].message;
  acquisition::Recording rec;
  rec.file = file_.path() + "#" + s.name() + (s.passes().size() > 1 ? "/pass" + std::to_string(pass.pass) : "");
  rec.format = "session";
  rec.units = "m";
  rec.subject = info.subject();
  rec.first_frame = static_cast<int>(std::min<std::uint32_t>(first.frame(), 65534)) + 1;
  if (info.up_axis().size() == 1) rec.declared_up_axis = info.up_axis()[0];
  rec.markers.labels.assign(info.labels().begin(), info.labels().end());
  rec.markers.rate_hz = s.rate();
  rec.markers.resize(static_cast<int>(rows), markers);
  if (s.skipped() > 0)
    rec.warnings.push_back(std::to_string(s.skipped()) + " frames with an implausible sequence number skipped");
  if (const std::size_t recorded = pass.last - pass.first + 1; rows > recorded)
    rec.warnings.push_back(std::to_string(rows - recorded) + " of " + std::to_string(rows) +
                           " rows have no recorded frame (sequence numbers lost live or in unreadable records): "
                           "written as all-missing");
  const std::uint64_t seq0 = first.sequence();
  for (std::size_t i = pass.first; i <= pass.last; ++i) {
    const proto::MarkerFrame& f = s.frames()[i].message;
    if (f.xyz_size() != 3 * markers)
      throw std::invalid_argument(file_.path() + ": session '" + s.name() + "' frame " + std::to_string(f.frame()) +
                                  " has " + std::to_string(f.xyz_size()) + " coordinates, expected " +
                                  std::to_string(3 * markers) + " (" + std::to_string(markers) + " labels)");
    const int row = static_cast<int>(f.sequence() - seq0);
    for (int k = 0; k < markers; ++k) {
      const bool missing = (k < f.missing_size() && f.missing(k)) || std::isnan(f.xyz(3 * k));
      if (missing) continue;  // resize() left it missing
      rec.markers.setPosition(row, k, Eigen::Vector3d(f.xyz(3 * k), f.xyz(3 * k + 1), f.xyz(3 * k + 2)));
      rec.markers.residual(row, k) = k < f.residual_size() ? f.residual(k) : 0.0f;
    }
  }
  PassEvents found = passEvents(s, pass, rec);
  rec.events = found.events;
  if (events) *events = std::move(found);
  return rec;
}

// --- CSV ---------------------------------------------------------------------------------------------

namespace {

/// What the CSV header needs before the first row: per (session, epoch) the labels of its first
/// SessionInfo (so frames before it get them too), the limbs summaries name, the aSpace width.
struct CsvPlan {
  std::map<std::string, std::map<std::uint64_t, std::vector<std::string>>> labels;
  std::vector<std::string> limbs;
  int aspace = 0;
};

void latency(CsvTable& t, const proto::LatencyRecord& l) {
  t.integer(l.capture_ns()).integer(l.received_ns()).integer(l.computed_ns()).integer(l.published_ns()).integer(l.arrived_ns());
}

/// The input frames a session's outputs came from lately: wire 1.0 outputs do not name their pass
/// (nor events their frame sequence); recent frames and phase states do.
struct RecentInput {
  std::deque<std::pair<std::uint64_t, std::uint32_t>> frames;  // (sequence, pass)
  std::deque<std::pair<std::uint32_t, std::uint64_t>> phases;  // (frame, frame_sequence)
  std::optional<std::uint32_t> passOf(std::uint64_t sequence) const {
    for (auto it = frames.rbegin(); it != frames.rend(); ++it)
      if (it->first == sequence) return it->second;
    return std::nullopt;
  }
};
constexpr std::size_t kRecent = 256;

using SessionFilter = std::function<bool(const std::string&)>;

CsvPlan planCsv(const SessionFile& file, const SessionFilter& wanted) {
  CsvPlan plan;
  forEachMessage(file, [&](const RecordView&, const stream::Envelope& m) {
    if (!wanted(m.topic.session)) return;
    if (const auto* i = std::get_if<proto::SessionInfo>(&m.message)) {
      plan.labels[m.topic.session].try_emplace(i->epoch(), i->labels().begin(), i->labels().end());
    } else if (const auto* p = std::get_if<proto::PhaseState>(&m.message)) {
      plan.aspace = std::max(plan.aspace, p->aspace_size());
    } else if (const auto* e = std::get_if<proto::PhaseEvent>(&m.message)) {
      if (e->has_summary())
        for (const auto& l : e->summary().limbs())
          if (std::find(plan.limbs.begin(), plan.limbs.end(), l.limb()) == plan.limbs.end()) plan.limbs.push_back(l.limb());
    }
  });
  return plan;
}

std::vector<std::string> framesHeader() {
  return {"session", "epoch", "sequence", "frame", "pass", "time_s", "receive_s", "marker", "x", "y", "z",
          "missing", "residual", "marker_index", "source_frame", "capture_ns", "latency_capture_ns",
          "latency_received_ns", "latency_computed_ns", "latency_published_ns", "latency_arrived_ns", "schema"};
}

std::vector<std::string> phaseHeader(const CsvPlan& plan) {
  std::vector<std::string> h{"session", "sequence", "frame", "frame_sequence", "time_s", "receive_s", "phase",
                             "arc_length", "stride", "phase_rate_hz", "cadence_steps_per_min", "distance",
                             "confidence", "status", "frames_lost", "gaps", "epoch", "pass",
                             "latency_capture_ns", "latency_received_ns", "latency_computed_ns",
                             "latency_published_ns", "latency_arrived_ns", "schema"};
  for (int k = 1; k <= plan.aspace; ++k) h.push_back("aspace_" + std::to_string(k));
  return h;
}

std::vector<std::string> eventsHeader(const CsvPlan& plan) {
  std::vector<std::string> h{"type", "session", "sequence", "frame", "keyframe", "stride", "time_s",
                             "receive_s", "start_time_s", "duration_s", "cadence_steps_per_min", "detail",
                             "epoch", "frame_sequence", "pass", "first_after_acquisition", "tracking_from",
                             "tracking_to", "reason", "latency_capture_ns", "latency_received_ns",
                             "latency_computed_ns", "latency_published_ns", "latency_arrived_ns", "schema"};
  for (const auto& l : plan.limbs) h.push_back("deviation_" + l + "_rad");
  return h;
}

const char* eventType(const proto::PhaseEvent& e) {
  return e.has_keyframe() ? "keyframe"
         : e.has_stride() ? "stride"
         : e.has_tracking() ? "tracking"
         : e.has_summary() ? "summary"
         : e.has_foot()    ? "foot"
                           : "other";
}

template <class T>
void optionalUnsigned(CsvTable& t, const std::optional<T>& v) {
  if (v) t.unsignedInteger(*v);
  else t.empty();
}

// The three tables, one row per marker sample, phase state and event of the wanted sessions.
class CsvWriter {
 public:
  CsvWriter(const std::string& dir, const SessionFile& file, CsvPlan plan)
      : plan_(std::move(plan)),
        frames_(path(dir, "frames.csv"), framesHeader()),
        phase_(path(dir, "phase.csv"), phaseHeader(plan_)),
        events_(path(dir, "events.csv"), eventsHeader(plan_)),
        t0_(file.statistics().firstReceiveNs()) {}

  void message(const RecordView& r, const stream::Envelope& m) {
    const std::string& s = m.topic.session;
    const double receive_s = (r.receive_ns - t0_) * 1e-9;
    RecentInput& in = recent_[s];
    if (const auto* i = std::get_if<proto::SessionInfo>(&m.message)) {
      current_[s].assign(i->labels().begin(), i->labels().end());
      current_epoch_[s] = i->epoch();
    } else if (const auto* f = std::get_if<proto::MarkerFrame>(&m.message)) {
      frame(s, receive_s, *f, in);
    } else if (const auto* p = std::get_if<proto::PhaseState>(&m.message)) {
      phase(s, receive_s, *p, in);
    } else if (const auto* e = std::get_if<proto::PhaseEvent>(&m.message)) {
      event(s, receive_s, *e, in);
    }
  }

  void finish() {
    frames_.finish();
    phase_.finish();
    events_.finish();
  }

 private:
  static std::string path(const std::string& dir, const char* name) { return (std::filesystem::path(dir) / name).string(); }

  // Labels: the SessionInfo in force for this run, else the first one the run sent (it may come
  // after its first frames), else the session's first at all.
  const std::vector<std::string>* labelsFor(const std::string& s, const proto::MarkerFrame& f) const {
    if (auto c = current_.find(s); c != current_.end() && current_epoch_.at(s) == f.epoch()) return &c->second;
    if (auto ps = plan_.labels.find(s); ps != plan_.labels.end() && !ps->second.empty()) {
      auto pe = ps->second.find(f.epoch());
      return pe != ps->second.end() ? &pe->second : &ps->second.begin()->second;
    }
    return nullptr;
  }

  void frame(const std::string& s, double receive_s, const proto::MarkerFrame& f, RecentInput& in) {
    const std::vector<std::string>* l = labelsFor(s, f);
    in.frames.emplace_back(f.sequence(), f.pass());
    if (in.frames.size() > kRecent) in.frames.pop_front();
    const int markers = f.xyz_size() / 3;
    for (int k = 0; k < markers; ++k) {
      const bool missing = (k < f.missing_size() && f.missing(k)) || std::isnan(f.xyz(3 * k));
      frames_.text(s).unsignedInteger(f.epoch()).unsignedInteger(f.sequence()).unsignedInteger(f.frame());
      frames_.unsignedInteger(f.pass()).number(f.time_s()).number(receive_s);
      frames_.text(l && k < static_cast<int>(l->size()) ? std::string_view((*l)[k]) : std::string_view());
      frames_.number(f.xyz(3 * k)).number(f.xyz(3 * k + 1)).number(f.xyz(3 * k + 2)).integer(missing ? 1 : 0);
      if (k < f.residual_size()) frames_.number(f.residual(k));
      else frames_.empty();
      frames_.integer(k).integer(f.source_frame()).integer(f.capture_ns());
      latency(frames_, f.latency());
      frames_.text(schemaText(f.schema()));
      frames_.endRow();
    }
  }

  void phase(const std::string& s, double receive_s, const proto::PhaseState& p, RecentInput& in) {
    in.phases.emplace_back(p.frame(), p.frame_sequence());
    if (in.phases.size() > kRecent) in.phases.pop_front();
    phase_.text(s).unsignedInteger(p.sequence()).unsignedInteger(p.frame()).unsignedInteger(p.frame_sequence());
    phase_.number(p.time_s()).number(receive_s).number(p.phase()).number(p.arc_length());
    phase_.unsignedInteger(p.stride()).number(p.phase_rate_hz()).number(p.cadence_steps_per_min());
    phase_.number(p.distance()).number(p.confidence()).text(stream::trackingStatusName(p.status()));
    phase_.unsignedInteger(p.frames_lost()).unsignedInteger(p.gaps()).unsignedInteger(p.epoch());
    optionalUnsigned(phase_, p.schema().minor() >= stream::WireCodec::kMinorWithPass ? std::optional<std::uint32_t>(p.pass())
                                                                                    : in.passOf(p.frame_sequence()));
    latency(phase_, p.latency());
    phase_.text(schemaText(p.schema()));
    for (int k = 0; k < plan_.aspace; ++k)
      if (k < p.aspace_size()) phase_.number(p.aspace(k));
      else phase_.empty();
    phase_.endRow();
  }

  void event(const std::string& s, double receive_s, const proto::PhaseEvent& e, const RecentInput& in) {
    std::optional<std::uint64_t> frame_sequence;
    std::optional<std::uint32_t> pass;
    if (e.schema().minor() >= stream::WireCodec::kMinorWithPass) {
      frame_sequence = e.frame_sequence();
      pass = e.pass();
    } else {
      for (auto it = in.phases.rbegin(); it != in.phases.rend(); ++it)
        if (it->first == e.frame()) {
          frame_sequence = it->second;
          break;
        }
      if (frame_sequence) pass = in.passOf(*frame_sequence);
    }
    events_.text(eventType(e)).text(s).unsignedInteger(e.sequence()).unsignedInteger(e.frame());
    if (e.has_keyframe()) events_.unsignedInteger(e.keyframe().index());
    else events_.empty();
    if (e.has_stride()) events_.unsignedInteger(e.stride().stride());
    else if (e.has_summary()) events_.unsignedInteger(e.summary().stride());
    else events_.empty();
    events_.number(e.time_s()).number(receive_s);
    if (e.has_stride())
      events_.number(e.stride().start_time_s()).number(e.stride().duration_s()).number(e.stride().cadence_steps_per_min());
    else
      events_.empty().empty().empty();
    eventDetail(e);
    events_.unsignedInteger(e.epoch());
    optionalUnsigned(events_, frame_sequence);
    optionalUnsigned(events_, pass);
    if (e.has_stride()) events_.integer(e.stride().first_after_acquisition() ? 1 : 0);
    else events_.empty();
    if (e.has_tracking())
      events_.text(stream::trackingStatusName(e.tracking().from()))
          .text(stream::trackingStatusName(e.tracking().to()))
          .text(e.tracking().reason());
    else
      events_.empty().empty().empty();
    latency(events_, e.latency());
    events_.text(schemaText(e.schema()));
    for (const auto& limb : plan_.limbs) {
      double value = NAN;
      if (e.has_summary())
        for (const auto& l : e.summary().limbs())
          if (l.limb() == limb) value = l.deviation();
      events_.number(value);
    }
    events_.endRow();
  }

  // "detail": a tracking change ("acquiring->tracking") or a foot event ("left strike", "right off").
  void eventDetail(const proto::PhaseEvent& e) {
    if (e.has_tracking())
      events_.text(std::string(stream::trackingStatusName(e.tracking().from())) + "->" +
                   stream::trackingStatusName(e.tracking().to()));
    else if (e.has_foot())
      events_.text(std::string(e.foot().foot() == proto::FOOT_LEFT ? "left" : "right") +
                   (e.foot().kind() == proto::FOOT_OFF ? " off" : " strike"));
    else
      events_.empty();
  }

  const CsvPlan plan_;
  CsvTable frames_, phase_, events_;
  const std::int64_t t0_;
  std::map<std::string, std::vector<std::string>> current_;  // labels in force per session
  std::map<std::string, std::uint64_t> current_epoch_;
  std::map<std::string, RecentInput> recent_;
};

}  // namespace

void SessionExporter::writeCsv(const std::string& dir, const std::vector<std::string>& sessions) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create directory: " + ec.message());
  const SessionFilter wanted = [&](const std::string& s) {
    return sessions.empty() || std::find(sessions.begin(), sessions.end(), s) != sessions.end();
  };
  CsvWriter csv(dir, file_, planCsv(file_, wanted));
  forEachMessage(file_, [&](const RecordView& r, const stream::Envelope& m) {
    if (wanted(m.topic.session)) csv.message(r, m);
  });
  csv.finish();
}

}  // namespace aspace::replay
