#include "aspace/replay/SessionExporter.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "aspace/stream/SequenceTracker.h"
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

std::string num(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string numf(float v) {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  return buf;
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

acquisition::Recording SessionExporter::recording(const std::string& session) const {
  const auto& known = file_.statistics().sessions();
  auto it = known.find(session);
  if (it == known.end() || it->second.frames == 0)
    throw std::invalid_argument(file_.path() + ": no frames of session '" + session + "' recorded");

  proto::SessionInfo info;
  bool have_info = false;
  std::vector<proto::MarkerFrame> frames;
  std::vector<proto::PhaseEvent> events;
  // The first publisher run, judged as a live receiver judges it (stream::SequenceTracker): a later
  // run is another trial; stale, suspect (an implausible jump) and rival frames are not rows.
  stream::SequenceStats sequence;
  std::uint64_t first_epoch = 0, skipped = 0;
  forEachMessage(file_, [&](const RecordView&, const stream::Envelope& m) {
    if (m.topic.session != session) return;
    if (const auto* f = std::get_if<proto::MarkerFrame>(&m.message)) {
      const auto seen = stream::SequenceTracker::observe(sequence, f->epoch(), f->sequence());
      if (seen.verdict == stream::SequenceVerdict::First) first_epoch = f->epoch();
      if (seen.verdict == stream::SequenceVerdict::Restart && f->epoch() == first_epoch) {
        skipped += frames.size();  // re-based within the run: what came before was a wrong number
        frames.clear();
        frames.push_back(*f);
        return;
      }
      if (seen.verdict == stream::SequenceVerdict::Suspect) ++skipped;
      const bool accepted = seen.verdict == stream::SequenceVerdict::First ||
                            seen.verdict == stream::SequenceVerdict::InOrder || seen.verdict == stream::SequenceVerdict::Gap;
      if (!accepted || f->epoch() != first_epoch) return;
      frames.push_back(*f);
    } else if (const auto* i = std::get_if<proto::SessionInfo>(&m.message)) {
      if (!have_info || frames.empty()) info = *i;
      have_info = true;
    } else if (const auto* e = std::get_if<proto::PhaseEvent>(&m.message)) {
      if (e->has_keyframe() || e->has_stride() || e->has_foot()) events.push_back(*e);
    }
  });
  if (frames.empty()) throw std::invalid_argument(file_.path() + ": no readable frames of session '" + session + "'");
  if (!have_info) throw std::invalid_argument(file_.path() + ": session '" + session + "' has frames but no SessionInfo (labels unknown)");
  const double rate = info.rate_hz();
  if (!(rate > 0)) throw std::invalid_argument(file_.path() + ": session '" + session + "' SessionInfo rate " + num(rate));
  const int markers = info.labels_size();
  // In unsigned arithmetic: a span of 2^63 or more must not wrap to a negative count that passes.
  const std::uint64_t span = frames.back().sequence() - frames.front().sequence();
  if (span >= static_cast<std::uint64_t>(kMaxRows))
    throw std::invalid_argument(file_.path() + ": session '" + session + "' spans " + std::to_string(span) +
                                " + 1 frames by sequence number (" + std::to_string(frames.front().sequence()) + " to " +
                                std::to_string(frames.back().sequence()) + "), more than the " + std::to_string(kMaxRows) +
                                " exportable");
  const int rows = static_cast<int>(span + 1);

  acquisition::Recording rec;
  rec.file = file_.path() + "#" + session;
  rec.format = "session";
  rec.units = "m";
  rec.subject = info.subject();
  rec.first_frame = static_cast<int>(frames.front().frame()) + 1;
  rec.markers.labels.assign(info.labels().begin(), info.labels().end());
  rec.markers.rate_hz = rate;
  rec.markers.resize(rows, markers);
  if (skipped > 0)
    rec.warnings.push_back(std::to_string(skipped) + " frames with an implausible sequence number skipped");
  if (static_cast<std::size_t>(rows) > frames.size())
    rec.warnings.push_back(std::to_string(rows - frames.size()) + " of " + std::to_string(rows) +
                           " rows have no recorded frame (sequence numbers lost live or in unreadable records): "
                           "written as all-missing");
  const std::uint64_t seq0 = frames.front().sequence();
  for (const auto& f : frames) {
    if (f.xyz_size() != 3 * markers)
      throw std::invalid_argument(file_.path() + ": session '" + session + "' frame " + std::to_string(f.frame()) +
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
  // Event times: the row whose frame matches the event's frame, searched forward (loops repeat
  // frame numbers), then the event's offset from that frame on the recording clock.
  // Sessions recorded from wire 1.1 carry the stage's detected foot events: those become the C3D's
  // "Foot Strike" / "Foot Off" (Left/Right) and stride starts "Stride Start"; before 1.1 the stride
  // starts were the only foot strikes there were.
  const bool foot_events = std::any_of(events.begin(), events.end(), [](const proto::PhaseEvent& e) { return e.has_foot(); });
  std::size_t cursor = 0;
  for (const auto& e : events) {
    auto find = [&](std::size_t from, std::size_t to) {
      for (std::size_t i = from; i < to; ++i)
        if (frames[i].frame() == e.frame()) return i;
      return frames.size();
    };
    std::size_t at = find(cursor, frames.size());
    if (at == frames.size()) at = find(0, cursor);  // events from several publishers need not arrive in frame order
    if (at == frames.size()) continue;              // detected on a frame that was not recorded
    cursor = at;
    const double row_time = (rec.first_frame - 1 + static_cast<double>(frames[at].sequence() - seq0)) / rate;
    acquisition::RecordingEvent out;
    if (e.has_stride()) {
      out.label = foot_events ? "Stride Start" : "Foot Strike";
      out.context = "Right";
      out.time_s = row_time + (e.stride().start_time_s() - frames[at].time_s());
    } else if (e.has_foot()) {
      out.label = e.foot().kind() == proto::FOOT_OFF ? "Foot Off" : "Foot Strike";
      out.context = e.foot().foot() == proto::FOOT_LEFT ? "Left" : "Right";
      out.time_s = row_time + (e.foot().time_s() - frames[at].time_s());
    } else {
      out.label = "Keyframe";
      out.context = "General";
      out.time_s = row_time + (e.keyframe().time_s() - frames[at].time_s());
    }
    rec.events.push_back(out);
  }
  std::stable_sort(rec.events.begin(), rec.events.end(),
                   [](const acquisition::RecordingEvent& a, const acquisition::RecordingEvent& b) { return a.time_s < b.time_s; });
  return rec;
}

void SessionExporter::writeCsv(const std::string& dir, const std::vector<std::string>& sessions) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create directory: " + ec.message());
  auto open = [&](const char* name) {
    std::ofstream out(std::filesystem::path(dir) / name, std::ios::trunc);
    if (!out) throw std::runtime_error((std::filesystem::path(dir) / name).string() + ": cannot create");
    return out;
  };
  std::ofstream frames_csv = open("frames.csv"), phase_csv = open("phase.csv"), events_csv = open("events.csv");
  frames_csv << "session,epoch,sequence,frame,pass,time_s,receive_s,marker,x,y,z,missing,residual\n";
  phase_csv << "session,sequence,frame,frame_sequence,time_s,receive_s,phase,arc_length,stride,phase_rate_hz,"
               "cadence_steps_per_min,distance,confidence,status,frames_lost,gaps\n";
  events_csv << "type,session,sequence,frame,keyframe,stride,time_s,receive_s,start_time_s,duration_s,"
                "cadence_steps_per_min,detail\n";
  std::map<std::string, std::vector<std::string>> labels;
  const std::int64_t t0 = file_.statistics().firstReceiveNs();
  auto wanted = [&](const std::string& s) {
    return sessions.empty() || std::find(sessions.begin(), sessions.end(), s) != sessions.end();
  };
  forEachMessage(file_, [&](const RecordView& r, const stream::Envelope& m) {
    const std::string& s = m.topic.session;
    if (!wanted(s)) return;
    const std::string receive_s = num((r.receive_ns - t0) * 1e-9);
    if (const auto* i = std::get_if<proto::SessionInfo>(&m.message)) {
      labels[s].assign(i->labels().begin(), i->labels().end());
    } else if (const auto* f = std::get_if<proto::MarkerFrame>(&m.message)) {
      const auto& l = labels[s];
      const int markers = f->xyz_size() / 3;
      const std::string prefix = s + "," + std::to_string(f->epoch()) + "," + std::to_string(f->sequence()) + "," +
                                 std::to_string(f->frame()) + "," + std::to_string(f->pass()) + "," + num(f->time_s()) +
                                 "," + receive_s + ",";
      for (int k = 0; k < markers; ++k) {
        const bool missing = (k < f->missing_size() && f->missing(k)) || std::isnan(f->xyz(3 * k));
        frames_csv << prefix << (k < static_cast<int>(l.size()) ? l[k] : "P" + std::to_string(k + 1)) << ","
                   << numf(f->xyz(3 * k)) << "," << numf(f->xyz(3 * k + 1)) << "," << numf(f->xyz(3 * k + 2)) << ","
                   << (missing ? 1 : 0) << "," << (k < f->residual_size() ? numf(f->residual(k)) : "") << "\n";
      }
    } else if (const auto* p = std::get_if<proto::PhaseState>(&m.message)) {
      phase_csv << s << "," << p->sequence() << "," << p->frame() << "," << p->frame_sequence() << "," << num(p->time_s())
                << "," << receive_s << "," << num(p->phase()) << "," << num(p->arc_length()) << "," << p->stride() << ","
                << num(p->phase_rate_hz()) << "," << num(p->cadence_steps_per_min()) << "," << num(p->distance()) << ","
                << num(p->confidence()) << "," << stream::trackingStatusName(p->status()) << "," << p->frames_lost() << "," << p->gaps()
                << "\n";
    } else if (const auto* e = std::get_if<proto::PhaseEvent>(&m.message)) {
      std::string type = "other", keyframe, stride, start, duration, cadence, detail;
      if (e->has_keyframe()) {
        type = "keyframe";
        keyframe = std::to_string(e->keyframe().index());
      } else if (e->has_stride()) {
        type = "stride";
        stride = std::to_string(e->stride().stride());
        start = num(e->stride().start_time_s());
        duration = num(e->stride().duration_s());
        cadence = num(e->stride().cadence_steps_per_min());
      } else if (e->has_tracking()) {
        type = "tracking";
        detail = std::string(stream::trackingStatusName(e->tracking().from())) + "->" + stream::trackingStatusName(e->tracking().to());
      } else if (e->has_summary()) {
        type = "summary";
        stride = std::to_string(e->summary().stride());
      } else if (e->has_foot()) {
        type = "foot";
        detail = std::string(e->foot().foot() == proto::FOOT_LEFT ? "left" : "right") +
                 (e->foot().kind() == proto::FOOT_OFF ? " off" : " strike");
      }
      for (char& c : detail)
        if (c == ',' || c == '\n') c = ' ';
      events_csv << type << "," << s << "," << e->sequence() << "," << e->frame() << "," << keyframe << "," << stride << ","
                 << num(e->time_s()) << "," << receive_s << "," << start << "," << duration << "," << cadence << ","
                 << detail << "\n";
    }
  });
  for (auto* f : {&frames_csv, &phase_csv, &events_csv}) {
    f->flush();
    if (!*f) throw std::runtime_error(dir + ": write failed");
  }
}

}  // namespace aspace::replay
