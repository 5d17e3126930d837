#include "aspace/replay/Exporter.h"

#include <array>
#include <fstream>
#include <stdexcept>

#include "aspace/acquisition/C3dWriter.h"
#include "aspace/replay/SessionExporter.h"
#include "aspace/replay/SessionFormat.h"

namespace aspace::replay {
namespace {

/// One session's marker frames with the detected events, as a C3D file.
class C3dExporter : public Exporter {
 public:
  std::string_view name() const override { return "c3d"; }
  std::string_view target() const override { return "FILE"; }
  std::string_view description() const override { return "Write one session (--session) as a C3D file with its detected events"; }
  std::string write(const SessionFile& file, const ExportRequest& request, const std::string& out) const override {
    const SessionExporter exporter(file);
    const std::string session = request.session.empty() ? exporter.defaultSession() : request.session;
    const auto rec = exporter.recording(session);
    acquisition::C3dWriter::write(rec, out);
    std::string line = session + " -> " + out + ": " + std::to_string(rec.frameCount()) + " frames, " +
                       std::to_string(rec.markers.markerCount()) + " markers, " + std::to_string(rec.events.size()) + " events";
    for (const auto& w : rec.warnings) line += "; " + w;
    return line;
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
const ModelExporter kModel;
const std::array<const Exporter*, 3> kExporters{&kC3d, &kCsv, &kModel};

}  // namespace

std::span<const Exporter* const> ExporterRegistry::all() { return kExporters; }

const Exporter* ExporterRegistry::find(std::string_view name) {
  for (const Exporter* e : kExporters)
    if (e->name() == name) return e;
  return nullptr;
}

}  // namespace aspace::replay
