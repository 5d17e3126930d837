// `aspace export FILE --c3d OUT.c3d | --trc OUT.trc | --mot OUT.mot [--session S] [--pass N] |
// --csv DIR | --mcap OUT.mcap [--sessions S...] | --model OUT`: a recorded session (a session file or
// an MCAP file) in other tools' formats. Every exporter of replay::ExporterRegistry is an option
// here; this file only wires them.
#include <iostream>
#include <map>
#include <memory>

#include "Command.h"
#include "aspace/replay/Exporter.h"
#include "aspace/replay/McapSession.h"

namespace aspace::cli {
namespace {

struct ExportOptions {
  std::string file;
  replay::ExportRequest request;
  std::map<std::string, std::string, std::less<>> outputs;  // exporter name -> OUT
};

int runExport(const ExportOptions& o) {
  std::vector<std::string> notes;
  const auto opened = replay::openRecording(o.file, &notes);  // a session file, or MCAP
  replay::SessionFile& file = *opened;
  if (file.closedCleanly()) file.verify();  // every record checked first: nothing is skipped unsaid
  for (const auto& w : file.issues()) std::cerr << "warning: " << o.file << ": byte " << w.offset << ": " << w.what << "\n";
  for (const auto& n : notes) std::cerr << "note: " << o.file << ": " << n << "\n";
  if (file.corruptRecords() > 0)
    std::cerr << "warning: " << o.file << ": " << file.corruptRecords() << " corrupt record(s) skipped: not exported\n";
  for (const replay::Exporter* exporter : replay::ExporterRegistry::all()) {
    const auto out = o.outputs.find(exporter->name());
    if (out == o.outputs.end() || out->second.empty()) continue;
    // Written first: should it throw, "export: " must not already be on the error line.
    const std::string summary = exporter->write(file, o.request, out->second);
    std::cerr << "export: " << summary << "\n";
  }
  return 0;
}

std::function<int()> configureExport(CLI::App& sub) {
  auto o = std::make_shared<ExportOptions>();
  sub.add_option("file", o->file, "Session file (or an MCAP file aspace wrote)")->required();
  std::vector<CLI::Option*> formats;
  for (const replay::Exporter* exporter : replay::ExporterRegistry::all()) {
    std::string& out = o->outputs[std::string(exporter->name())];
    formats.push_back(sub.add_option("--" + std::string(exporter->name()), out, std::string(exporter->description()))
                          ->type_name(std::string(exporter->target())));
  }
  sub.add_option("--session", o->request.session, "Session for single-session formats (default: the only one)");
  sub.add_option("--sessions", o->request.sessions, "Sessions for multi-session formats (default: all)");
  sub.add_option("--pass", o->request.pass, "Loop pass for per-pass formats (default: every pass, one file each)");
  sub.callback([formats] {
    std::size_t given = 0;
    std::string names;
    for (CLI::Option* f : formats) {
      given += f->count();
      names += (names.empty() ? "" : ", ") + f->get_name();
    }
    if (given == 0) throw CLI::ValidationError("give at least one of " + names);
  });
  return [o] { return runExport(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(export_, "export", "Export a recorded session to C3D, CSV, MCAP, OpenSim TRC/MOT or its model",
                        configureExport);

}  // namespace aspace::cli
