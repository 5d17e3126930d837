// `aspace export FILE --c3d OUT.c3d [--session S] | --csv DIR [--sessions S...] | --model OUT`:
// a recorded session as a standard C3D file (with detected events), as tidy CSV, or its model.
#include <fstream>
#include <iostream>
#include <memory>

#include "Command.h"
#include "aspace/acquisition/C3dWriter.h"
#include "aspace/replay/SessionExporter.h"

namespace aspace::cli {
namespace {

struct ExportOptions {
  std::string file, c3d, csv, model, session;
  std::vector<std::string> sessions;
};

int runExport(const ExportOptions& o) {
  replay::SessionFile file(o.file);
  for (const auto& w : file.issues()) std::cerr << "warning: " << o.file << ": byte " << w.offset << ": " << w.what << "\n";
  replay::SessionExporter exporter(file);
  if (!o.c3d.empty()) {
    const std::string session = o.session.empty() ? exporter.defaultSession() : o.session;
    const auto rec = exporter.recording(session);
    acquisition::C3dWriter::write(rec, o.c3d);
    std::cerr << "export: " << session << " -> " << o.c3d << ": " << rec.frameCount() << " frames, "
              << rec.markers.markerCount() << " markers, " << rec.events.size() << " events\n";
  }
  if (!o.csv.empty()) {
    exporter.writeCsv(o.csv, o.sessions);
    std::cerr << "export: " << o.csv << "/{frames,phase,events}.csv\n";
  }
  if (!o.model.empty()) {
    std::string name;
    const auto model = file.attachment(replay::SessionFormat::kAttachmentModel, &name);
    if (!model) throw std::runtime_error(o.file + ": no model embedded (record with --model FILE)");
    std::ofstream out(o.model, std::ios::binary | std::ios::trunc);
    out.write(model->data(), static_cast<std::streamsize>(model->size()));
    if (!out) throw std::runtime_error(o.model + ": write failed");
    std::cerr << "export: model " << name << " (" << model->size() << " bytes) -> " << o.model << "\n";
  }
  return 0;
}

std::function<int()> configureExport(CLI::App& sub) {
  auto o = std::make_shared<ExportOptions>();
  sub.add_option("file", o->file, "Session file")->required();
  auto* c3d = sub.add_option("--c3d", o->c3d, "Write one session as a C3D file");
  sub.add_option("--session", o->session, "Session for --c3d (default: the only one)");
  auto* csv = sub.add_option("--csv", o->csv, "Write frames.csv, phase.csv, events.csv into DIR");
  sub.add_option("--sessions", o->sessions, "Sessions for --csv (default: all)");
  auto* model = sub.add_option("--model", o->model, "Write the embedded model file to OUT");
  sub.callback([c3d, csv, model] {
    if (c3d->count() + csv->count() + model->count() == 0) throw CLI::ValidationError("give --c3d, --csv or --model");
  });
  return [o] { return runExport(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(export_, "export", "Export a recorded session to C3D or CSV", configureExport);

}  // namespace aspace::cli
