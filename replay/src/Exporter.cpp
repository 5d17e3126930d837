#include "aspace/replay/Exporter.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "aspace/acquisition/C3dWriter.h"
#include "aspace/acquisition/StorageWriter.h"
#include "aspace/acquisition/TrcWriter.h"
#include "aspace/replay/McapSession.h"
#include "aspace/replay/SessionExporter.h"
#include "aspace/replay/SessionFormat.h"

namespace aspace::replay {
namespace {

/// OUT for a pass: OUT itself when it is the only file, else OUT with "-passN" before its extension.
std::string passPath(const std::string& out, std::uint32_t pass, bool several) {
  if (!several) return out;
  const std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + "-pass" + std::to_string(pass) + p.extension().string())).string();
}

std::string eventsSummary(const PassEvents& e, std::size_t written) {
  std::string s = std::to_string(written) + " events (" + std::to_string(e.keyframes) + " key-frames, " +
                  std::to_string(e.stride_starts) + " stride starts, " + std::to_string(e.foot_events) +
                  (e.foot_source == "wire" ? " foot strikes and foot offs of the online stage"
                                           : std::string(" foot strikes") + (e.foot_source == "markers" ? " detected from the markers" : "")) +
                  ")";
  std::string left;
  auto add = [&](std::size_t n, const char* what) {
    if (n > 0) left += (left.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  if (!e.foot_note.empty()) s += "; no foot strikes: " + e.foot_note;
  add(e.outside_range, "outside the frames");
  add(e.duplicates, "repeated");
  add(e.unmatched, "of frames not in this run");
  if (written < e.events.size()) add(e.events.size() - written, "beyond the format's capacity");
  return left.empty() ? s : s + "; left out: " + left;
}

/// The recording's warnings (rows without a frame, skipped numbers) after a pass's summary.
std::string withWarnings(std::string line, const acquisition::Recording& rec) {
  for (const auto& w : rec.warnings) line += "; " + w;
  return line;
}

/// A format written one loop pass per file: C3D, TRC, MOT.
class PassExporter : public Exporter {
 public:
  std::string write(const SessionFile& file, const ExportRequest& request, const std::string& out) const override {
    const SessionExporter exporter(file);
    const RecordedSession session(file, request.session.empty() ? exporter.defaultSession() : request.session);
    const auto passes = SessionExporter::passesToExport(session, request.pass);
    std::string summary;
    for (const auto& pass : passes) {
      const std::string path = passPath(out, pass.pass, passes.size() > 1);
      summary += (summary.empty() ? "" : "\n  ") + session.name() + " pass " + std::to_string(pass.pass) + " -> " + path +
                 ": " + writePass(exporter, session, pass, path);
    }
    return summary;
  }

 protected:
  virtual std::string writePass(const SessionExporter& exporter, const RecordedSession& session,
                                const RecordedSession::Pass& pass, const std::string& path) const = 0;
};

/// One session's marker frames with its gait events, one C3D file per loop pass.
class C3dExporter : public PassExporter {
 public:
  std::string_view name() const override { return "c3d"; }
  std::string_view target() const override { return "FILE"; }
  std::string_view description() const override {
    return "Write one session (--session) as C3D with its gait events, one file per loop pass (or --pass N)";
  }

 protected:
  std::string writePass(const SessionExporter& exporter, const RecordedSession& session, const RecordedSession::Pass& pass,
                        const std::string& path) const override {
    PassEvents events;
    auto rec = exporter.recording(session, pass, &events);
    if (rec.events.size() > acquisition::C3dWriter::kMaxEvents) rec.events.resize(acquisition::C3dWriter::kMaxEvents);
    acquisition::C3dWriter::write(rec, path);
    return withWarnings(std::to_string(rec.frameCount()) + " frames, " + std::to_string(rec.markers.markerCount()) +
                            " markers, " + eventsSummary(events, rec.events.size()),
                        rec);
  }
};

/// OpenSim TRC: markers in metres, turned to OpenSim's Y-up frame.
class TrcExporter : public PassExporter {
 public:
  std::string_view name() const override { return "trc"; }
  std::string_view target() const override { return "FILE"; }
  std::string_view description() const override {
    return "Write one session's markers as an OpenSim TRC file (Y up, metres), one per loop pass (or --pass N)";
  }

 protected:
  std::string writePass(const SessionExporter& exporter, const RecordedSession& session, const RecordedSession::Pass& pass,
                        const std::string& path) const override {
    const auto rec = exporter.recording(session, pass);
    acquisition::TrcWriter::write(rec, path);
    const char up = rec.declared_up_axis;
    return withWarnings(std::to_string(rec.frameCount()) + " frames, " + std::to_string(rec.markers.markerCount()) +
                            " markers, " +
                            (up == 'z' || up == 'x' ? std::string("turned from ") + up + " up to Y up"
                                                    : std::string("Y up as recorded")),
                        rec);
  }
};

/// OpenSim storage (.mot) of the tracked phase, the aSpace coordinates and event markers per frame.
class MotExporter : public PassExporter {
 public:
  std::string_view name() const override { return "mot"; }
  std::string_view target() const override { return "FILE"; }
  std::string_view description() const override {
    return "Write one session's phase states, aSpace coordinates and events as an OpenSim storage (.mot), one per loop pass";
  }

 protected:
  std::string writePass(const SessionExporter& exporter, const RecordedSession& session, const RecordedSession::Pass& pass,
                        const std::string& path) const override {
    PassEvents events;
    const auto rec = exporter.recording(session, pass, &events);
    const acquisition::StorageTable table = storage(session, pass, rec, events, path);
    if (table.rows.empty())
      throw std::invalid_argument(session.file() + ": session '" + session.name() + "' pass " + std::to_string(pass.pass) +
                                  ": no phase states recorded (record the online stage's output too)");
    acquisition::StorageWriter::write(table, path);
    return std::to_string(table.rows.size()) + " phase states, " + std::to_string(table.columns.size()) + " columns";
  }

 public:
  static acquisition::StorageTable storage(const RecordedSession& s, const RecordedSession::Pass& pass,
                                           const acquisition::Recording& rec, const PassEvents& events,
                                           const std::string& path) {
    acquisition::StorageTable t;
    t.name = std::filesystem::path(path).filename().string();
    t.columns = {"time", "phase", "arc_length", "stride", "phase_rate_hz", "cadence_steps_per_min", "distance",
                 "confidence", "status"};
    int dims = 0;
    for (const auto& p : s.phases())
      if (p.frame != RecordedSession::npos && p.frame >= pass.first && p.frame <= pass.last)
        dims = std::max(dims, p.message.aspace_size());
    for (int k = 1; k <= dims; ++k) t.columns.push_back("aspace_" + std::to_string(k));
    const std::size_t first_event_column = t.columns.size();
    t.columns.insert(t.columns.end(), {"keyframe", "stride_start", "foot_strike_right", "foot_strike_left",
                                       "foot_off_right", "foot_off_left"});
    const double rate = s.rate(), offset = s.clockOffset(pass);
    const std::uint64_t seq0 = s.frames()[pass.first].message.sequence();
    std::vector<std::size_t> row_of_frame;  // pass row -> table row
    for (const auto& p : s.phases()) {
      if (p.frame == RecordedSession::npos || p.frame < pass.first || p.frame > pass.last) continue;
      const auto& m = p.message;
      std::vector<double> row{m.time_s() - offset, m.phase(), m.arc_length(), static_cast<double>(m.stride()),
                              m.phase_rate_hz(), m.cadence_steps_per_min(), m.distance(), m.confidence(),
                              static_cast<double>(m.status())};
      for (int k = 0; k < dims; ++k) row.push_back(k < m.aspace_size() ? m.aspace(k) : NAN);
      row.resize(t.columns.size(), 0.0);
      const std::size_t pass_row = static_cast<std::size_t>(s.frames()[p.frame].message.sequence() - seq0);
      if (row_of_frame.size() <= pass_row) row_of_frame.resize(pass_row + 1, RecordedSession::npos);
      row_of_frame[pass_row] = t.rows.size();
      t.rows.push_back(std::move(row));
    }
    // Each event marks the row of the frame nearest its time: the key-frame's number, else 1.
    for (const auto& e : events.events) {
      std::size_t column = 0;
      double value = 1;
      if (e.label.rfind("Keyframe ", 0) == 0) {
        column = first_event_column;
        value = std::stod(e.label.substr(9));
      } else if (e.label == "Stride Start") {
        column = first_event_column + 1;
      } else if (e.label == "Foot Strike") {
        column = first_event_column + (e.context == "Left" ? 3 : 2);
      } else if (e.label == "Foot Off") {
        column = first_event_column + (e.context == "Left" ? 5 : 4);
      } else {
        continue;
      }
      const long row = std::lround((e.time_s - rec.timeOfRow(0)) * rate);
      if (row < 0 || static_cast<std::size_t>(row) >= row_of_frame.size() || row_of_frame[row] == RecordedSession::npos) continue;
      t.rows[row_of_frame[row]][column] = value;
    }
    return t;
  }
};

/// Tidy frames.csv, phase.csv and events.csv of the sessions (--sessions, default all).
class CsvExporter : public Exporter {
 public:
  std::string_view name() const override { return "csv"; }
  std::string_view target() const override { return "DIR"; }
  std::string_view description() const override { return "Write frames.csv, phase.csv, events.csv into DIR (--sessions, default all)"; }
  std::string write(const SessionFile& file, const ExportRequest& request, const std::string& out) const override {
    SessionExporter(file).writeCsv(out, request.sessions);
    return out + "/{frames,phase,events}.csv";
  }
};

/// Every recorded message as MCAP (protobuf schemas, one channel per topic), for Foxglove and mcap tools.
class McapExporter : public Exporter {
 public:
  std::string_view name() const override { return "mcap"; }
  std::string_view target() const override { return "FILE"; }
  std::string_view description() const override {
    return "Write every recorded message as MCAP (one channel per topic, protobuf schemas; --sessions, default all)";
  }
  std::string write(const SessionFile& file, const ExportRequest& request, const std::string& out) const override {
    const auto s = McapSession::write(file, request.sessions, out);
    return out + ": " + std::to_string(s.messages) + " messages on " + std::to_string(s.channels) + " channels in " +
           std::to_string(s.chunks) + " chunks, " + std::to_string(s.attachments) + " attachments";
  }
};

/// The model file the recorder embedded.
class ModelExporter : public Exporter {
 public:
  std::string_view name() const override { return "model"; }
  std::string_view target() const override { return "FILE"; }
  std::string_view description() const override { return "Write the embedded model file to FILE"; }
  std::string write(const SessionFile& file, const ExportRequest&, const std::string& out) const override {
    std::string model_name;
    const auto model = file.attachment(SessionFormat::kAttachmentModel, &model_name);
    if (!model) throw std::runtime_error(file.path() + ": no model embedded (record with --model FILE)");
    std::ofstream os(out, std::ios::binary | std::ios::trunc);
    os.write(model->data(), static_cast<std::streamsize>(model->size()));
    if (!os) throw std::runtime_error(out + ": write failed");
    return "model " + model_name + " (" + std::to_string(model->size()) + " bytes) -> " + out;
  }
};

const C3dExporter kC3d;
const CsvExporter kCsv;
const McapExporter kMcap;
const TrcExporter kTrc;
const MotExporter kMot;
const ModelExporter kModel;
const std::array<const Exporter*, 6> kExporters{&kC3d, &kCsv, &kMcap, &kTrc, &kMot, &kModel};

}  // namespace

std::span<const Exporter* const> ExporterRegistry::all() { return kExporters; }

const Exporter* ExporterRegistry::find(std::string_view name) {
  for (const Exporter* e : kExporters)
    if (e->name() == name) return e;
  return nullptr;
}

}  // namespace aspace::replay
