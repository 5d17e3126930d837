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
  std::string error;    ///< py-c3d's refusal or the script's failure, when !ok
  nlohmann::json file;  ///< what py-c3d read (fields in read_c3d_pyc3d.py)
};

/// Reads `path` with py-c3d. `samples` false leaves out the coordinates (long files).
inline PyC3dResult readWithPyC3d(const std::string& path, bool samples = true) {
  const std::string cmd = "/usr/bin/python3 " + std::string(ASPACE_SOURCE_DIR) + "/tests/replay/read_c3d_pyc3d.py " +
                          (samples ? "" : "--no-samples ") + "'" + path + "' 2>&1";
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
    r.error = cmd + ": " + text;
    return r;
  }
  try {
    r.file = nlohmann::json::parse(text);
    r.ok = true;
  } catch (const std::exception& e) {
    r.error = cmd + ": not JSON (" + e.what() + "): " + text.substr(0, 400);
  }
  return r;
}

/// py-c3d's warnings other than those every file without analog channels gets.
inline std::vector<std::string> unexpectedWarnings(const nlohmann::json& file) {
  std::vector<std::string> out;
  for (const auto& w : file["warnings"])
    if (w != "No analog data found in file.") out.push_back(w);
  return out;
}

}  // namespace aspace::test
