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

// --verify: every record checked, whatever the footer says; a damaged file is an error (exit 1),
// after what it holds has been printed.
int verdict(const SessionsOptions& o, const replay::SessionFile& f) {
  if (!o.verify || f.corruptRecords() == 0) return 0;
  std::uint64_t bytes = 0;
  for (const auto& i : f.issues())
    if (i.offset < f.dataEnd()) bytes += i.length;
  std::cerr << "error: " << o.file << ": " << f.corruptRecords() << " corrupt record(s), " << bytes
            << " bytes: what they held is lost (readers skip them; `aspace sessions repair` rebuilds the summary)\n";
  return 1;
}

int runInfo(const SessionsOptions& o) {
  replay::SessionFile f(o.file);
  if (o.verify) f.verify();
  nlohmann::json j = describe(f);
  if (o.verify) j["verified"] = f.corruptRecords() == 0;
  for (const auto& i : f.issues()) std::cerr << "warning: " << o.file << ": byte " << i.offset << ": " << i.what << "\n";
  if (o.json) {
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return verdict(o, f);
  }
  std::cout << o.file << ": " << (f.closedCleanly() ? "closed cleanly" : "recovered (not closed cleanly)") << ", "
            << f.size() << " bytes, " << j["records"] << " records, " << std::fixed << std::setprecision(3)
            << j["duration_s"].get<double>() << " s\n";
  if (!f.closedCleanly())
    std::cout << "  torn tail: " << f.tornTailBytes() << " bytes, corrupt records skipped: " << f.corruptRecords() << "\n";
  else if (f.statistics().corruptRecords() > 0)
    std::cout << "  corrupt records skipped (found by repair): " << f.statistics().corruptRecords() << ", "
              << f.statistics().corruptBytes() << " bytes\n";
  else if (o.verify)
    std::cout << "  verified: " << (f.corruptRecords() == 0 ? "every record checks out" : "corrupt records found") << "\n";
  for (const auto& [name, c] : f.statistics().sessions()) {
    std::cout << "  session " << name << ": " << c.frames << " frames, " << std::setprecision(3) << c.durationS()
              << " s, gaps " << c.gaps << " (" << c.frames_lost << " frames lost live), restarts " << c.restarts
              << ", phase states " << c.phase_states << ", events " << c.events << " (" << c.keyframe_events
              << " key-frames, " << c.stride_events << " strides)\n";
  }
  for (const auto& a : f.statistics().attachments())
    std::cout << "  attachment: " << (a.kind == 1 ? "model " : "kind " + std::to_string(a.kind) + " ") << a.name
              << " (" << a.size << " bytes)\n";
  return verdict(o, f);
}

int runRepair(const SessionsOptions& o) {
  const auto r = replay::SessionFile::repair(o.file);
  for (const auto& i : r.corrupt) std::cerr << "warning: " << o.file << ": byte " << i.offset << ": " << i.what << "\n";
  if (r.was_clean) {
    std::cout << o.file << ": already clean (every record checks out), " << r.size << " bytes\n";
    return 0;
  }
  std::uint64_t bytes = 0;
  for (const auto& i : r.corrupt) bytes += i.length;
  std::cout << o.file << ": repaired, " << r.size << " bytes; torn tail dropped: " << r.torn_tail_bytes
            << " bytes; corrupt records: " << r.corrupt.size() << " (" << bytes
            << " bytes, unreadable, skipped by readers and counted in the summary)\n";
  return 0;
}

std::function<int()> configureSessions(CLI::App& sub) {
  auto o = std::make_shared<SessionsOptions>();
  sub.require_subcommand(1);
  CLI::App* info = sub.add_subcommand("info", "Sessions, duration, frames, live gaps, events, clean or recovered");
  info->add_option("file", o->file, "Session file")->required();
  info->add_flag("--json", o->json, "Machine-readable output");
  info->add_flag("--verify", o->verify, "Check every record's checksum even when the file was closed cleanly; exit 1 if any is corrupt");
  CLI::App* repair = sub.add_subcommand("repair", "Truncate a torn tail and write the index, summary and footer");
  repair->add_option("file", o->file, "Session file")->required();
  return [o, info, repair] { return info->parsed() ? runInfo(*o) : repair->parsed() ? runRepair(*o) : 2; };
}

}  // namespace

ASPACE_REGISTER_COMMAND(sessions, "sessions", "Inspect or repair recorded session files", configureSessions);

}  // namespace aspace::cli
