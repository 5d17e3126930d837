#pragma once
// Shared by the tests of train/compare: the real recordings they use (CMU subjects 7 and 35 in
// data/amc/cmu), a model trained once on them, and a runner for the `aspace` executable.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "TrainingJob.h"
#include "common/FileBytes.h"

namespace aspace::testing {

inline std::string cmu(const std::string& file) { return std::string(ASPACE_DATA_DIR) + "/amc/cmu/" + file; }

inline std::vector<std::string> subject7() {
  std::vector<std::string> f;
  for (int i = 1; i <= 11; ++i) f.push_back(cmu((i < 10 ? "07_0" : "07_") + std::to_string(i) + ".amc"));
  return f;
}

inline std::vector<std::string> subject35() {
  std::vector<std::string> f;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 15, 16})
    f.push_back(cmu((i < 10 ? "35_0" : "35_") + std::to_string(i) + ".amc"));
  return f;
}

inline std::vector<std::string> subjects7and35() {
  auto f = subject7();
  const auto g = subject35();
  f.insert(f.end(), g.begin(), g.end());
  return f;
}

/// The model trained on all walks of subjects 7 and 35 (computed once per test binary).
inline const cli::TrainingResult& cmuTraining() {
  static const cli::TrainingResult r = cli::trainFromFiles(subjects7and35(), cli::TrainingOptions{});
  return r;
}

struct RunResult {
  int status = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) { return readBytes(path); }

/// Runs `aspace ARGS` (arguments already shell-safe), capturing stdout and stderr.
inline RunResult runAspace(const std::string& args, const std::string& tag) {
  const std::string dir = std::filesystem::temp_directory_path() / ("aspace_cli_" + tag);
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string(ASPACE_BINARY) + " " + args + " >" + dir + "/out 2>" + dir + "/err";
  RunResult r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(dir + "/out");
  r.err = slurp(dir + "/err");
  return r;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

}  // namespace aspace::testing
