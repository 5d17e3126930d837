#pragma once
// The npm packages a test needs, installed from a package.json + package-lock.json committed in the
// source tree (tests/js/, examples/node/) with `npm ci --ignore-scripts`, once per lock file, into the
// cache folder the browser tests use too ($XDG_CACHE_HOME or ~/.cache/aspace/<folder>-<hash of the
// lock>, so the default and sanitizer builds share one install; the build tree when there is no
// home). Concurrent test processes take turns through a file lock. Without node or npm a test is
// skipped, saying so, except under CI=true, where that is a failure (as for the browser tests).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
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

/// True under CI=true: a test that needs a tool must not be skipped there.
inline bool underCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

/// node_modules of the source folder `source_dir` (relative to the source tree), installed once per
/// lock file; "" with `why` set when npm fails (its output is in `why`).
inline std::string nodeModules(const std::string& source_dir, std::string* why) {
  namespace fs = std::filesystem;
  const fs::path source = fs::path(ASPACE_SOURCE_DIR) / source_dir;
  const std::string lock_text = readText(source / "package-lock.json");
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a: a stable name for this lock file's install
  for (const unsigned char c : lock_text) hash = (hash ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  std::string name = source_dir;
  for (char& c : name)
    if (c == '/') c = '-';
  fs::path target;
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  std::error_code ec;
  if (xdg && *xdg) target = fs::path(xdg) / "aspace";
  else if (home && *home) target = fs::path(home) / ".cache" / "aspace";
  if (target.empty() || (fs::create_directories(target, ec), ec)) target = fs::path(ASPACE_BUILD_DIR) / "npm";
  target /= name + "-" + hex;
  fs::create_directories(target);
  const int lock = ::open((target / ".npm-lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (lock >= 0) ::flock(lock, LOCK_EX);
  const fs::path stamp = target / "node_modules" / ".aspace-lock";
  std::string result = (target / "node_modules").string();
  if (!fs::exists(stamp) || readText(stamp) != lock_text) {
    fs::copy_file(source / "package.json", target / "package.json", fs::copy_options::overwrite_existing);
    fs::copy_file(source / "package-lock.json", target / "package-lock.json", fs::copy_options::overwrite_existing);
    const std::string log = (target / "npm-ci.log").string();
    const std::string cmd = "cd '" + target.string() + "' && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error >'" +
                            log + "' 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      if (why) *why = "npm ci in " + target.string() + " failed:\n" + readText(log);
      result.clear();
    } else {
      fs::copy_file(source / "package-lock.json", stamp, fs::copy_options::overwrite_existing);
    }
  }
  if (lock >= 0) ::close(lock);
  return result;
}

}  // namespace aspace::test
