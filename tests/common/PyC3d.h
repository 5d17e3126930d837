#pragma once
// C3D files read by py-c3d (third_party/pyc3d, through tests/replay/read_c3d_pyc3d.py), a reader the
// project did not write, for tests to compare with what was exported. Debian's python3 with
// python3-numpy (scripts/install-deps); the test fails, naming the reason, when either is missing.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace aspace::test {

struct PyC3dResult {
  bool ok = false;
  std::string error;                ///< py-c3d's refusal or the script's failure, when !ok
  std::vector<nlohmann::json> files;  ///< what py-c3d read, per file (fields in read_c3d_pyc3d.py)
  const nlohmann::json& file() const { return files.at(0); }
};

/// Reads every file of `paths` with py-c3d in one process (importing numpy is most of the time a
/// small file takes), with coordinates, then those of `no_samples` without them (long files).
inline PyC3dResult readWithPyC3d(const std::vector<std::string>& paths, const std::vector<std::string>& no_samples = {}) {
  std::string cmd = "/usr/bin/python3 " + std::string(ASPACE_SOURCE_DIR) + "/tests/replay/read_c3d_pyc3d.py";
  for (const auto& p : paths) cmd += " '" + p + "'";
  if (!no_samples.empty()) cmd += " --no-samples";
  for (const auto& p : no_samples) cmd += " '" + p + "'";
  cmd += " 2>&1";
  PyC3dResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) {
    r.error = "cannot run " + cmd;
    return r;
  }
  std::string text;
  char buf[65536];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) text.append(buf, n);
  const int status = ::pclose(pipe);
  if (status != 0) {
    r.error = cmd + ": " + text.substr(text.rfind('\n', text.size() - 2) + 1);
    return r;
  }
  try {
    for (std::size_t pos = 0; pos < text.size();) {
      const std::size_t end = text.find('\n', pos);
      r.files.push_back(nlohmann::json::parse(text.substr(pos, end - pos)));
      pos = end == std::string::npos ? text.size() : end + 1;
    }
  } catch (const std::exception& e) {
    r.error = cmd + ": not JSON (" + e.what() + "): " + text.substr(0, 400);
    return r;
  }
  r.ok = r.files.size() == paths.size() + no_samples.size();
  if (!r.ok) r.error = cmd + ": " + std::to_string(r.files.size()) + " results";
  return r;
}

/// One file.
inline PyC3dResult readWithPyC3d(const std::string& path) { return readWithPyC3d(std::vector<std::string>{path}); }

/// py-c3d's warnings other than those every file without analog channels gets.
inline std::vector<std::string> unexpectedWarnings(const nlohmann::json& file) {
  std::vector<std::string> out;
  for (const auto& w : file.at("warnings"))
    if (w != "No analog data found in file.") out.push_back(w);
  return out;
}

}  // namespace aspace::test
