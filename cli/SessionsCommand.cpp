// `aspace sessions info FILE [--json]` and `aspace sessions repair FILE`: what a session file holds
// (recovering it in memory when it was not closed cleanly), and making a recovered file clean.
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "aspace/replay/SessionFile.h"

namespace aspace::cli {
namespace {

struct SessionsOptions {
  std::string file;
  bool json = false;
  bool verify = false;
};

nlohmann::json describe(replay::SessionFile& f) {
  nlohmann::json j;
  j["file"] = f.path();
  j["bytes"] = f.size();
  j["closed_cleanly"] = f.closedCleanly();
  j["recovered"] = !f.closedCleanly();
  j["torn_tail_bytes"] = f.tornTailBytes();
  j["corrupt_records"] = f.corruptRecords();
  nlohmann::json issues = nlohmann::json::array();
  for (const auto& i : f.issues()) issues.push_back({{"offset", i.offset}, {"length", i.length}, {"what", i.what}});
  j["issues"] = issues;
  nlohmann::json stats;
  f.statistics().toJson(stats);
  j["records"] = stats["records"];
  j["sessions"] = stats["sessions"];
  j["attachments"] = stats["attachments"];
  const auto& s = f.statistics();
  j["duration_s"] = s.lastReceiveNs() > s.firstReceiveNs() ? (s.lastReceiveNs() - s.firstReceiveNs()) * 1e-9 : 0.0;
  j["frames"] = s.totalFrames();
  j["index_entries"] = f.index().size();
  return j;
}

int runInfo(const SessionsOptions& o) {
  replay::SessionFile f(o.file);
  if (o.verify) f.verify();
  const nlohmann::json j = describe(f);
  for (const auto& i : f.issues()) std::cerr << "warning: " << o.file << ": byte " << i.offset << ": " << i.what << "\n";
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << o.file << ": " << (f.closedCleanly() ? "closed cleanly" : "recovered (not closed cleanly)") << ", "
            << f.size() << " bytes, " << j["records"] << " records, " << std::fixed << std::setprecision(3)
            << j["duration_s"].get<double>() << " s\n";
  if (!f.closedCleanly())
    std::cout << "  torn tail: " << f.tornTailBytes() << " bytes, corrupt records skipped: " << f.corruptRecords() << "\n";
  for (const auto& [name, c] : f.statistics().sessions()) {
    std::cout << "  session " << name << ": " << c.frames << " frames, " << std::setprecision(3) << c.durationS()
              << " s, gaps " << c.gaps << " (" << c.frames_lost << " frames lost live), restarts " << c.restarts
              << ", phase states " << c.phase_states << ", events " << c.events << " (" << c.keyframe_events
              << " key-frames, " << c.stride_events << " strides)\n";
  }
  for (const auto& a : f.statistics().attachments())
    std::cout << "  attachment: " << (a.kind == 1 ? "model " : "kind " + std::to_string(a.kind) + " ") << a.name
              << " (" << a.size << " bytes)\n";
  return 0;
}

int runRepair(const SessionsOptions& o) {
  bool clean = false;
  {
    replay::SessionFile f(o.file);
    clean = f.closedCleanly();
    for (const auto& i : f.issues()) std::cerr << "warning: " << o.file << ": byte " << i.offset << ": " << i.what << "\n";
  }
  const auto size = replay::SessionFile::repair(o.file);
  std::cout << o.file << ": " << (clean ? "already clean" : "repaired") << ", " << size << " bytes\n";
  return 0;
}

std::function<int()> configureSessions(CLI::App& sub) {
  auto o = std::make_shared<SessionsOptions>();
  sub.require_subcommand(1);
  CLI::App* info = sub.add_subcommand("info", "Sessions, duration, frames, live gaps, events, clean or recovered");
  info->add_option("file", o->file, "Session file")->required();
  info->add_flag("--json", o->json, "Machine-readable output");
  info->add_flag("--verify", o->verify, "Check every record's checksum even when the file was closed cleanly");
  CLI::App* repair = sub.add_subcommand("repair", "Truncate a torn tail and write the index, summary and footer");
  repair->add_option("file", o->file, "Session file")->required();
  return [o, info, repair] { return info->parsed() ? runInfo(*o) : repair->parsed() ? runRepair(*o) : 2; };
}

}  // namespace

ASPACE_REGISTER_COMMAND(sessions, "sessions", "Inspect or repair recorded session files", configureSessions);

}  // namespace aspace::cli
