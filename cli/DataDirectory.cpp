#include "DataDirectory.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace aspace::cli {

std::string dataDirectory() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("ASPACE_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // ASPACE_INSTALLED_DATA_DIR: the install's data folder relative to its bin folder (GNUInstallDirs).
    const fs::path installed = (exe.parent_path() / ASPACE_INSTALLED_DATA_DIR).lexically_normal();
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  return ASPACE_SOURCE_DATA_DIR;
}

}  // namespace aspace::cli
