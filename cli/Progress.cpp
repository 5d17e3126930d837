#include "Progress.h"

#include <unistd.h>

#include <cstdio>

namespace aspace::cli {
namespace {
bool g_printed = false;
}

Progress terminalProgress(const std::string& command) {
  if (!isatty(STDERR_FILENO)) return {};
  return [command](const std::string& stage, int done, int total, const std::string& item) {
    std::fprintf(stderr, "\r\033[K%s: %s %d/%d %s", command.c_str(), stage.c_str(), done, total, item.c_str());
    std::fflush(stderr);
    g_printed = true;
  };
}

void endProgress() {
  if (g_printed) std::fprintf(stderr, "\r\033[K");
  g_printed = false;
}

}  // namespace aspace::cli
