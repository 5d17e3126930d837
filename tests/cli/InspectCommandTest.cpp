// Runs the real `aspace inspect` executable on recordings in data/ and parses its JSON.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

namespace {
struct CommandRun {
  int status = -1;
  std::string out;
  std::string err;
};

CommandRun runAspace(const std::string& args) {
  const auto err_path = std::filesystem::temp_directory_path() / ("inspect_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(ASPACE_BINARY) + " " + args + " 2>" + err_path.string();
  CommandRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int raw = ::pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream e(err_path);
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  std::filesystem::remove(err_path);
  return r;
}

std::string data(const std::string& rel) { return std::string(ASPACE_DATA_DIR) + "/" + rel; }
}  // namespace

TEST(InspectCommand, JsonForC3dWithEvents) {
  const CommandRun r = runAspace("inspect --json " + data("c3d/btk/PiG_Motion-FlatFoot-Full.c3d"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["format"], "c3d");
  EXPECT_EQ(j["processor"], "intel");
  EXPECT_EQ(j["storage"], "float");
  EXPECT_EQ(j["rate_hz"], 100.0);
  EXPECT_EQ(j["first_frame"], 148);
  EXPECT_EQ(j["frames"], 315);
  EXPECT_EQ(j["markers"], 193);
  EXPECT_EQ(j["labels"].size(), 193u);
  EXPECT_EQ(j["labels"][0], "RFHD");
  EXPECT_EQ(j["units"], "mm");
  EXPECT_EQ(j["up_axis"], "z");
  EXPECT_EQ(j["marker_set"], "plug-in-gait");
  EXPECT_TRUE(j["joints_missing"].empty());
  EXPECT_EQ(j["posture_variant"], "full");
  ASSERT_EQ(j["events"].size(), 12u);
  int right_strikes = 0;
  for (const auto& e : j["events"]) right_strikes += e["label"] == "Foot Strike" && e["context"] == "Right";
  EXPECT_EQ(right_strikes, 4);
  ASSERT_EQ(j["strides"].size(), 3u);
  EXPECT_EQ(j["strides"][0]["source"], "events");
  EXPECT_NEAR(j["strides"][0]["start_s"].get<double>(), 1.53, 1e-6);
  EXPECT_NEAR(j["strides"][0]["end_s"].get<double>(), 2.54, 1e-6);
}

TEST(InspectCommand, SeveralFilesOneBadStillReportsTheOthers) {
  const CommandRun r = runAspace("inspect --json " + data("amc/cmu/07_06.amc") + " " + data("c3d/btk/Empty.c3d") + " " +
                          data("trc/opensim/subject01_walk1.trc"));
  EXPECT_EQ(r.status, 1);
  // Exactly one stderr line, naming the file.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_EQ(r.err.rfind("error: " + data("c3d/btk/Empty.c3d") + ": ", 0), 0u) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["format"], "amc");
  EXPECT_EQ(j[0]["marker_set"], "cmu-asf");
  EXPECT_EQ(j[0]["up_axis"], "y");
  EXPECT_EQ(j[0]["frames"], 417);
  ASSERT_EQ(j[0]["strides"].size(), 2u);
  EXPECT_EQ(j[0]["strides"][0]["source"], "detected");
  EXPECT_FALSE(j[0].contains("processor"));
  EXPECT_EQ(j[1]["format"], "trc");
  EXPECT_EQ(j[1]["marker_set"], "opensim-gait2354");
  EXPECT_EQ(j[1]["rate_hz"], 60.0);
  EXPECT_EQ(j[1]["frames"], 151);
  EXPECT_EQ(j[1]["markers"], 41);
}

TEST(InspectCommand, UserMarkerSetFileAndUpAxisOverride) {
  const auto path = std::filesystem::temp_directory_path() / ("inspect_set_" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream f(path);
    f << R"({"name": "lab-lower", "joints": {
      "pelvis": [["LASI", "RASI", "SACR"]],
      "left_hip": [{"LASI": 0.71, "RASI": 0.05, "SACR": 0.24}],
      "right_hip": [{"RASI": 0.71, "LASI": 0.05, "SACR": 0.24}],
      "left_knee": "LKNE", "right_knee": "RKNE", "left_ankle": "LANK", "right_ankle": "RANK"}})";
  }
  const std::string file = data("c3d/c3d.org/sample03/gait-pig.c3d");
  CommandRun r = runAspace("inspect --json --marker-set " + path.string() + " --up-axis z " + file);
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["marker_set"], "lab-lower");
  EXPECT_EQ(j["up_axis_source"], "given");
  EXPECT_EQ(j["posture_variant"], "lower");
  EXPECT_EQ(j["joints_missing"].size(), 8u);  // thorax, shoulders, elbows, wrists, head
  EXPECT_EQ(j["strides"].size(), 1u);
  // A bad marker-set file: status 1 and the reason on stderr.
  {
    std::ofstream f(path);
    f << R"({"name": "bad", "joints": {"left_knie": "LKNE"}})";
  }
  r = runAspace("inspect --json --marker-set " + path.string() + " " + file);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("unknown joint \"left_knie\""), std::string::npos) << r.err;
  std::filesystem::remove(path);
  r = runAspace("inspect --marker-set no-such-preset " + file);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("neither a preset"), std::string::npos) << r.err;
}

TEST(InspectCommand, HumanSummary) {
  const CommandRun r = runAspace("inspect " + data("c3d/c3d.org/sample32/vicon_zerowire.c3d"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("marker set  plug-in-gait"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3.990 - 5.210 s  (events)"), std::string::npos) << r.out;
}
}  // namespace ASPACE_TEST_FILE
