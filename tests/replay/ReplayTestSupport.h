#pragma once
// Helpers shared by the replay tests: child processes of the real `aspace` binary (spawn, signal,
// wait), scratch directories, real frames from data/ through the real FileFrameSource.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "common/FileBytes.h"
#include "common/SignalReadiness.h"

namespace aspace::replay::testing {

inline std::string dataFile(const std::string& rel) { return std::string(ASPACE_DATA_DIR) + "/" + rel; }

/// A fresh directory under the system temp dir, removed at destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("aspace_replay_" + tag + "_" + std::to_string(::getpid()) + "_" +
                                                      std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// An ipc:// endpoint in this directory (no TCP port to collide with parallel test runs).
  std::string endpoint(const std::string& name) const { return "ipc://" + file(name + ".sock"); }

 private:
  std::filesystem::path path_;
};

/// A child running build/cli/aspace with arguments; stderr (and stdout) go to a log file.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& log) : log_(log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      std::vector<char*> argv;
      static std::string binary = ASPACE_BINARY;
      argv.push_back(binary.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(binary.c_str(), argv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// Waits until the process has installed its handler for `sig` (common/SignalReadiness.h).
  bool waitForHandler(int sig, int timeout_ms) const { return test::waitUntilCatches(pid_, sig, timeout_ms); }
  /// Exit status (or 128 + signal); -1 on timeout (the child is then killed).
  int wait(double timeout_s = 30.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    for (;;) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) break;
      if (std::chrono::steady_clock::now() > until) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        reaped_ = true;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    reaped_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string output() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::string log_;
};

/// Runs `aspace args...` to completion; returns the exit status, output in `out`.
inline int runAspace(const std::vector<std::string>& args, const std::string& log, std::string* out = nullptr,
                     double timeout_s = 60.0) {
  Child c(args, log);
  const int rc = c.wait(timeout_s);
  if (out) *out = c.output();
  return rc;
}

/// Waits until `path` exists and has at least `bytes` bytes.
inline bool waitForFile(const std::string& path, std::uintmax_t bytes, double timeout_s = 10.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) >= bytes) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

using aspace::testing::readBytes;
using aspace::testing::writeBytes;

}  // namespace aspace::replay::testing
