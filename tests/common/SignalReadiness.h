#pragma once
// Whether a child process has installed its handler for a signal yet (its SigCgt mask in
// /proc/PID/status). A signal sent before that meets the default action (SIGINT, SIGTERM and SIGUSR1
// all terminate), which a fixed sleep cannot rule out when a sanitizer build starts slowly under load.
#include <sys/types.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace aspace::test {

inline bool catchesSignal(pid_t pid, int sig) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("SigCgt:", 0) != 0) continue;
    const unsigned long long caught = std::stoull(line.substr(7), nullptr, 16);
    return (caught & (1ULL << (sig - 1))) != 0;
  }
  return false;
}

/// True once `pid` catches `sig`; false when timeout_ms pass first.
inline bool waitUntilCatches(pid_t pid, int sig, int timeout_ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < until) {
    if (catchesSignal(pid, sig)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace aspace::test
