#pragma once
// The npm packages a test needs, installed from a package.json + package-lock.json committed in the
// source tree (tests/js/, examples/node/) with `npm ci` into the build tree, once: later runs reuse
// them while the lock file is unchanged. Concurrent test processes take turns through a file lock.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace aspace::test {

inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// True when `node` and `npm` can be run.
inline bool haveNode() { return std::system("node --version >/dev/null 2>&1 && npm --version >/dev/null 2>&1") == 0; }

/// node_modules of the source folder `source_dir` (relative to the source tree), installed under the
/// build tree; "" with `why` set when npm fails (its output is in `why`).
inline std::string nodeModules(const std::string& source_dir, std::string* why) {
  namespace fs = std::filesystem;
  const fs::path source = fs::path(ASPACE_SOURCE_DIR) / source_dir;
  const fs::path target = fs::path(ASPACE_BUILD_DIR) / "npm" / source_dir;
  fs::create_directories(target);
  const int lock = ::open((target / ".lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (lock >= 0) ::flock(lock, LOCK_EX);
  const std::string wanted = readText(source / "package-lock.json");
  const bool current = fs::exists(target / "node_modules" / ".package-lock.json") &&
                       readText(target / "package-lock.json") == wanted && readText(target / "package.json") == readText(source / "package.json");
  std::string result = (target / "node_modules").string();
  if (!current) {
    fs::copy_file(source / "package.json", target / "package.json", fs::copy_options::overwrite_existing);
    fs::copy_file(source / "package-lock.json", target / "package-lock.json", fs::copy_options::overwrite_existing);
    const std::string log = (target / "npm-ci.log").string();
    const std::string cmd = "cd '" + target.string() + "' && npm ci --no-audit --no-fund --loglevel=error >'" + log + "' 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      if (why) *why = "npm ci in " + target.string() + " failed:\n" + readText(log);
      result.clear();
    }
  }
  if (lock >= 0) ::close(lock);
  return result;
}

}  // namespace aspace::test
