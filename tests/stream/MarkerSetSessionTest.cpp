// A user marker set travels with its session (SessionInfo.marker_set_json, wire 1.4): the real
// `aspace capture --marker-set FILE`, `aspace online` and `aspace listen` over loopback track a
// recording whose labels no preset knows (CMU 35_01 with every bone renamed B00, B01, ...); and
// a file of two subjects is two sessions.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "OnlineFixture.h"
#include "aspace/acquisition/C3dWriter.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/acquisition/TextParsing.h"
#include "common/Relabel.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using aspace::test::lines;
using nlohmann::json;

namespace {
std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }
}  // namespace

TEST(MarkerSetSession, AUserSetTravelsWithItsSessionToTheOnlineStage) {
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  // 35.asf / 35_01.amc with opaque bone names, and the set that names them.
  const std::string asf = aspace::acquisition::readTextFile(aspace::test::kCmu + "35.asf");
  const std::string amc = aspace::acquisition::readTextFile(aspace::test::kCmu + "35_01.amc");
  std::map<std::string, std::string> names;
  int k = 0;
  for (const char* bone : {"lhipjoint", "lfemur", "ltibia", "lfoot", "ltoes", "rhipjoint", "rfemur", "rtibia", "rfoot",
                           "rtoes", "lowerback", "upperback", "thorax", "lowerneck", "upperneck", "head", "lclavicle",
                           "lhumerus", "lradius", "lwrist", "lhand", "lfingers", "lthumb", "rclavicle", "rhumerus",
                           "rradius", "rwrist", "rhand", "rfingers", "rthumb"})
    names[bone] = "B" + std::to_string(10 + k++);
  const std::string dir = std::string(::testing::TempDir()) + "aspace_set_session_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/walk.asf") << aspace::testing::renameTokens(asf, names);
  std::ofstream(dir + "/walk.amc") << aspace::testing::renameTokens(amc, names);
  auto b = [&](const char* bone) { return names.at(bone); };
  const json set = {{"name", "opaque-bones"},
                    {"kind", "bone-ends"},
                    {"joints",
                     {{"pelvis", "root"}, {"left_hip", b("lhipjoint")}, {"right_hip", b("rhipjoint")},
                      {"left_knee", b("lfemur")}, {"right_knee", b("rfemur")}, {"left_ankle", b("ltibia")},
                      {"right_ankle", b("rtibia")}, {"thorax", b("thorax")}, {"left_shoulder", b("lclavicle")},
                      {"right_shoulder", b("rclavicle")}, {"left_elbow", b("lhumerus")}, {"right_elbow", b("rhumerus")},
                      {"left_wrist", b("lradius")}, {"right_wrist", b("rradius")}, {"head", b("head")}}}};
  std::ofstream(dir + "/set.json") << set.dump(2);

  const int cap = freePortPair(), onl = freePortPair();
  ChildProcess online("online", {ASPACE_BINARY, "online", "--model", model, "--frames", ep(cap), "--publish", ep(onl)});
  ASSERT_TRUE(online.waitForErr("publishing on", 10000)) << online.err();
  ChildProcess listen("listen", {ASPACE_BINARY, "listen", ep(onl), "--json", "--count", "60", "--timeout", "30"});
  ChildProcess capture("capture", {ASPACE_BINARY, "capture", dir + "/walk.amc", "--publish", ep(cap), "--marker-set",
                                   dir + "/set.json", "--source-rate", "120", "--speed", "4", "--loop", "--quiet"});
  ASSERT_EQ(listen.wait(40000), 0) << listen.err() << online.err();
  int phases = 0, locked = 0, infos = 0;
  for (const auto& line : lines(listen.out())) {
    if (!line.starts_with("{")) continue;
    const json j = json::parse(line);
    if (j["type"] == "session") {
      ++infos;
      EXPECT_EQ(j["marker_set"], "opaque-bones");
      EXPECT_TRUE(j["marker_set_file"].get<bool>());
    }
    if (j["type"] != "phase") continue;
    ++phases;
    EXPECT_EQ(j["session"], "walk");
    locked += j["status"] == "locked";
  }
  EXPECT_GT(phases, 30);
  EXPECT_GT(locked, 0) << "the session was never tracked";
  capture.signal(SIGINT);
  online.signal(SIGINT);
  EXPECT_EQ(capture.wait(5000), 0);
  EXPECT_EQ(online.wait(5000), 0);
  std::filesystem::remove_all(dir);
}

// Two labelled subjects in one C3D (PiG_Motion-FlatFoot-Full.c3d as "A:..." and "B:...", made by
// the test): the real `aspace capture` publishes one session per subject, each with its own
// markers and the preset it chose; `--subject B` publishes that one only.
TEST(MarkerSetSession, TwoSubjectsInOneFileAreTwoSessions) {
  const std::string dir = std::string(::testing::TempDir()) + "aspace_two_subjects_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const auto pig = aspace::acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
  aspace::acquisition::C3dWriter::write(aspace::testing::twoSubjects(pig), dir + "/two.c3d");
  for (const std::string subject : {"", "B"}) {
    SCOPED_TRACE("--subject '" + subject + "'");
    const int cap = freePortPair();
    std::vector<std::string> args{ASPACE_BINARY, "capture", dir + "/two.c3d", "--publish", ep(cap), "--speed", "4", "--loop"};
    if (!subject.empty()) args.insert(args.end(), {"--subject", subject});
    ChildProcess capture("capture", args);
    // Publishing first, so the listener's state snapshot holds every session's SessionInfo.
    ASSERT_TRUE(capture.waitForErr("capture: publishing", 15000)) << capture.err();
    ChildProcess listen("listen", {ASPACE_BINARY, "listen", ep(cap), "--json", "--count", "40", "--timeout", "20"});
    ASSERT_EQ(listen.wait(30000), 0) << listen.err() << capture.err();
    std::map<std::string, int> frames;
    std::map<std::string, json> infos;
    for (const auto& line : lines(listen.out())) {
      if (!line.starts_with("{")) continue;
      const json j = json::parse(line);
      if (j["type"] == "session") infos[j["session"].get<std::string>()] = j;
      if (j["type"] == "frame") ++frames[j["session"].get<std::string>()];
    }
    const std::vector<std::string> expected =
        subject.empty() ? std::vector<std::string>{"two-A", "two-B"} : std::vector<std::string>{"two"};
    EXPECT_EQ(infos.size(), expected.size());
    for (const auto& s : expected) {
      ASSERT_TRUE(infos.count(s)) << s << "\n" << listen.out().substr(0, 600);
      EXPECT_EQ(infos[s]["marker_set"], "plug-in-gait");
      EXPECT_EQ(infos[s]["subject"], subject.empty() ? s.substr(4) : subject);
      EXPECT_EQ(infos[s]["labels"].size(), static_cast<std::size_t>(pig.markers.markerCount()));
      EXPECT_GT(frames[s], 0) << s;
    }
    capture.signal(SIGINT);
    EXPECT_EQ(capture.wait(5000), 0);
  }
  std::filesystem::remove_all(dir);
}
}  // namespace ASPACE_TEST_FILE
