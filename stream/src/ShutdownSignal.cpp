#include "aspace/stream/ShutdownSignal.h"

#include <csignal>

namespace aspace::stream {

std::atomic<bool>& ShutdownSignal::flag() {
  static std::atomic<bool> requested{false};
  return requested;
}

namespace {
extern "C" void onShutdownSignal(int) { ShutdownSignal::request(); }
}  // namespace

void ShutdownSignal::install() {
  flag();  // construct the flag before any signal can arrive
  struct sigaction action {};
  action.sa_handler = onShutdownSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGHUP, &action, nullptr);  // a closed terminal or ssh session: stop cleanly, as for SIGTERM
}

}  // namespace aspace::stream
