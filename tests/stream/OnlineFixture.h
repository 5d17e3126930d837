#pragma once
// A model for the online tests, trained once per test binary by the real `aspace evaluate --train`
// on CMU subject 07 only, so subject 35 (the walker the tests track) is never seen in training.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ChildProcess.h"
#include "aspace/stream/OnlineStage.h"

namespace aspace::test {

inline const std::string kCmu = std::string(ASPACE_DATA_DIR) + "/amc/cmu/";

inline std::vector<std::string> subject07Trials() {
  std::vector<std::string> out;
  for (int i = 1; i <= 11; ++i) out.push_back(kCmu + (i < 10 ? "07_0" : "07_") + std::to_string(i) + ".amc");
  return out;
}

/// Path of the subject-07 model (trains it on first use). Empty + test failure when training fails.
inline const std::string& subject07Model() {
  static std::string path;
  if (!path.empty()) return path;
  const std::string file = std::string(::testing::TempDir()) + "aspace_online_07_" + std::to_string(::getpid()) + ".aspace";
  std::vector<std::string> argv{ASPACE_BINARY, "evaluate", kCmu + "35_01.amc", "--json", "--save-model", file, "--train"};
  for (const auto& t : subject07Trials()) argv.push_back(t);
  ChildProcess train("train", argv);
  const auto rc = train.wait(120000);
  EXPECT_EQ(rc, 0) << train.err();
  if (rc == 0 && std::filesystem::exists(file)) path = file;
  return path;
}

/// Options of an in-process online stage reading one capture publisher over TCP loopback,
/// publishing on a free loopback port, without state endpoints.
inline stream::OnlineStageOptions loopbackStageOptions(const std::string& capture_endpoint) {
  stream::OnlineStageOptions options;
  options.frame_endpoints = {capture_endpoint};
  options.frame_state_endpoints = {"-"};
  options.publish = "tcp://127.0.0.1:0";
  options.state = "-";
  return options;
}

}  // namespace aspace::test
