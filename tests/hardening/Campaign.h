#pragma once
// The hardening campaign's shared parts (docs/hardening.md): the fixed seed, short (CI) or full
// (scripts/harden, ASPACE_HARDEN_FULL=1) form, a runner of the real `aspace` binary with a time
// limit and its peak RSS (wait4), the verdict on a command given a bad input (read, refused with
// "error: FILE: reason", or failed: crash, hang, another exit status, an unnamed error), and the
// table of outcomes per case class that scripts/harden prints.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/FileBytes.h"

namespace aspace::harden {

/// The campaign's seed: every generated case is the same on every run.
inline std::uint64_t seed() {
  const char* s = std::getenv("ASPACE_HARDEN_SEED");
  return s && *s ? std::strtoull(s, nullptr, 0) : 0x14A5E5EDull;
}
/// Full form (scripts/harden) or the short form CI runs.
inline bool full() {
  const char* s = std::getenv("ASPACE_HARDEN_FULL");
  return s && std::string(s) == "1";
}
/// n in the full form, n_short in CI.
inline int count(int n, int n_short) { return full() ? n : n_short; }

inline std::string data(const std::string& rel) { return std::string(ASPACE_DATA_DIR) + "/" + rel; }

using aspace::testing::readBytes;
using aspace::testing::writeBytes;

/// A scratch directory for one class of cases, removed at the end.
class Scratch {
 public:
  explicit Scratch(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() / ("aspace_harden_" + tag + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

struct CommandRun {
  int status = -1;         ///< exit status, -1 when killed by a signal or timed out
  int signal = 0;          ///< the signal that ended it (0: none)
  bool timed_out = false;  ///< killed after the time limit: a hang
  long max_rss_kb = 0;     ///< peak resident set (ru_maxrss)
  double seconds = 0;
  std::string out, err;
};

/// Runs `aspace ARGS` with stdin from /dev/null, killing it (SIGKILL) after timeout_s.
inline CommandRun run(const std::vector<std::string>& args, double timeout_s = 10.0) {
  static int counter = 0;
  const std::string base = std::filesystem::temp_directory_path() /
                           ("aspace_harden_run_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const std::string out_path = base + ".out", err_path = base + ".err";
  std::vector<std::string> argv_strings{ASPACE_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  CommandRun r;
  const auto until = start + std::chrono::duration<double>(timeout_s);
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() > until) {
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &usage);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.max_rss_kb = usage.ru_maxrss;
  if (!r.timed_out && WIFEXITED(status)) r.status = WEXITSTATUS(status);
  if (!r.timed_out && WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = readBytes(out_path);
  r.err = readBytes(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return r;
}

enum class Outcome { Read, Refused, Failed };

/// Read (exit 0), refused (exit 1 with a line "error: F: reason" for one of `files`), or failed
/// (crash, hang, another status, an error that does not name the file); `why` says which.
inline Outcome judge(const CommandRun& r, const std::vector<std::string>& files, std::string& why) {
  if (r.timed_out) return why = "hang: killed after the time limit", Outcome::Failed;
  if (r.signal) return why = "crash: signal " + std::to_string(r.signal), Outcome::Failed;
  if (r.status == 0) return Outcome::Read;
  if (r.status != 1) return why = "exit status " + std::to_string(r.status) + ": " + r.err.substr(0, 300), Outcome::Failed;
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);)
    for (const auto& f : files)
      if (line.starts_with("error: " + f + ": ") && line.size() > f.size() + 9) return Outcome::Refused;
  return why = "exit 1 without \"error: FILE: reason\": " + r.err.substr(0, 300), Outcome::Failed;
}

/// Outcomes per case class, for the table scripts/harden prints (and docs/hardening.md states).
class Ledger {
 public:
  static Ledger& instance() {
    static Ledger ledger;
    return ledger;
  }
  void add(const std::string& klass, Outcome outcome, long rss_kb) {
    std::lock_guard<std::mutex> lock(mutex_);
    Row& row = rows_[klass];
    ++row.cases;
    if (outcome == Outcome::Read) ++row.read;
    if (outcome == Outcome::Refused) ++row.refused;
    if (outcome == Outcome::Failed) ++row.failed;
    row.max_rss_kb = std::max(row.max_rss_kb, rss_kb);
  }
  /// Appends the table to $ASPACE_HARDEN_REPORT (one JSON object per class), when set.
  ~Ledger() {
    const char* path = std::getenv("ASPACE_HARDEN_REPORT");
    if (!path || !*path) return;
    std::ofstream out(path, std::ios::app);
    for (const auto& [klass, row] : rows_)
      out << "{\"class\":\"" << klass << "\",\"cases\":" << row.cases << ",\"read\":" << row.read << ",\"refused\":"
          << row.refused << ",\"failed\":" << row.failed << ",\"max_rss_kb\":" << row.max_rss_kb << "}\n";
  }

 private:
  struct Row {
    int cases = 0, read = 0, refused = 0, failed = 0;
    long max_rss_kb = 0;
  };
  std::mutex mutex_;
  std::map<std::string, Row> rows_;
};

/// Runs `args` on a bad input, records the outcome under `klass` and checks it: no crash, hang or
/// unnamed error, and peak RSS within rss_limit_kb. Returns the run for further checks.
inline CommandRun expectReadOrRefused(const std::string& klass, const std::string& name, const std::vector<std::string>& args,
                               const std::vector<std::string>& files, long rss_limit_kb, double timeout_s = 10.0) {
  CommandRun r = run(args, timeout_s);
  std::string why;
  const Outcome o = judge(r, files, why);
  Ledger::instance().add(klass, o, r.max_rss_kb);
  EXPECT_NE(o, Outcome::Failed) << klass << " / " << name << ": " << why;
  EXPECT_LE(r.max_rss_kb, rss_limit_kb) << klass << " / " << name << ": peak RSS " << r.max_rss_kb << " kB";
  return r;
}

/// Deterministic positions in [lo, hi): evenly spread, then jittered by the campaign's generator.
inline std::vector<std::size_t> spread(std::size_t lo, std::size_t hi, int n, std::mt19937_64& rng) {
  std::vector<std::size_t> out;
  if (hi <= lo || n <= 0) return out;
  for (int i = 0; i < n; ++i) {
    const std::size_t step = (hi - lo) / static_cast<std::size_t>(n);
    const std::size_t base = lo + step * static_cast<std::size_t>(i);
    out.push_back(step > 1 ? base + rng() % step : base);
  }
  return out;
}

/// The last JSON object of `type` in a process's output (lines may carry a prefix: "online: {...}").
inline nlohmann::json lastJson(const std::string& text, const std::string& type) {
  nlohmann::json found;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (const auto at = line.find('{'); at != std::string::npos) {
      try {
        const nlohmann::json j = nlohmann::json::parse(line.substr(at));
        if (j.is_object() && j.value("type", "") == type) found = j;
      } catch (const nlohmann::json::exception&) {
      }
    }
  return found;
}

/// Peak resident set of a running process (VmHWM in /proc/PID/status), kB; 0 when unknown.
inline long peakRssKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.starts_with("VmHWM:")) return std::strtol(line.c_str() + 6, nullptr, 10);
  return 0;
}

}  // namespace aspace::harden
