// Works on arrival (issue 13), through the real `aspace` executable: a recording with labels no
// preset knows works with a user marker-set file on inspect, train, evaluate and compare; the
// resolution explains itself; `marker-set suggest` writes a starter file; a lower-body recording
// is tracked with the model's lower-body twin (or told which `train --variant` would serve);
// Qualisys.c3d's strides come from its events in train as in inspect; the compatibility table.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "CliFixtures.h"
#include "aspace/acquisition/C3dWriter.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/model/ModelFile.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::testing;
using nlohmann::json;

namespace {
std::string data(const std::string& rel) { return std::string(ASPACE_DATA_DIR) + "/" + rel; }
std::string temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "aspace_labs_cli";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// PiG_Motion-FlatFoot-Full.c3d with every label replaced by "Mnn" (a lab whose labels no preset
// knows), and the marker-set file that names them.
struct UnknownLab {
  std::string c3d, set;
};
const UnknownLab& unknownLab() {
  static const UnknownLab lab = [] {
    UnknownLab l{temp("unknown_lab.c3d"), temp("unknown_lab.json")};
    acquisition::Recording r = acquisition::readRecording(data("c3d/btk/PiG_Motion-FlatFoot-Full.c3d"));
    std::map<std::string, std::string> code;
    for (std::size_t i = 0; i < r.markers.labels.size(); ++i) {
      char name[16];
      std::snprintf(name, sizeof name, "M%03zu", i);
      code[r.markers.labels[i]] = name;
      r.markers.labels[i] = name;
    }
    acquisition::C3dWriter::write(r, l.c3d);
    auto c = [&](const char* pig) { return code.at(pig); };
    const json set = {
        {"name", "unknown-lab"},
        {"joints",
         {{"pelvis", {c("LASI"), c("RASI"), c("LPSI"), c("RPSI")}},
          {"left_hip", {{{c("LASI"), 0.71}, {c("RASI"), 0.05}, {c("LPSI"), 0.12}, {c("RPSI"), 0.12}}}},
          {"right_hip", {{{c("RASI"), 0.71}, {c("LASI"), 0.05}, {c("LPSI"), 0.12}, {c("RPSI"), 0.12}}}},
          {"left_knee", c("LKNE")}, {"right_knee", c("RKNE")}, {"left_ankle", c("LANK")}, {"right_ankle", c("RANK")},
          {"left_heel", c("LHEE")}, {"right_heel", c("RHEE")}, {"thorax", {c("C7"), c("CLAV")}},
          {"left_shoulder", c("LSHO")}, {"right_shoulder", c("RSHO")}, {"left_elbow", c("LELB")}, {"right_elbow", c("RELB")},
          {"left_wrist", {c("LWRA"), c("LWRB")}}, {"right_wrist", {c("RWRA"), c("RWRB")}},
          {"head", {c("LFHD"), c("RFHD"), c("LBHD"), c("RBHD")}}}}};
    std::ofstream(l.set) << set.dump(2);
    return l;
  }();
  return lab;
}

// The CMU 07+35 model (with its lower-body twin), saved once.
const std::string& cmuModel() {
  static const std::string path = [] {
    const std::string p = temp("cmu0735.aspace");
    model::ModelFile::save(cmuTraining().model, p);
    return p;
  }();
  return path;
}
}  // namespace

TEST(LabsCommand, QualisysStridesComeFromItsEventsInTrainAsInInspect) {
  const auto inspect = runAspace("inspect --json " + data("c3d/ezc3d/Qualisys.c3d"), "labs_q1");
  ASSERT_EQ(inspect.status, 0) << inspect.err;
  const auto i = json::parse(inspect.out);
  ASSERT_FALSE(i["strides"].empty());
  EXPECT_EQ(i["strides"][0]["source"], "events");  // header events RHS/LHS
  const auto train = runAspace("train --json " + data("c3d/ezc3d/Qualisys.c3d") + " " + data("c3d/btk/Gait.c3d") + " -o " +
                                   temp("q.aspace") + " --variant lower",
                               "labs_q2");
  ASSERT_EQ(train.status, 0) << train.err;
  const auto t = json::parse(train.out);
  EXPECT_EQ(t["trials"][0]["stride_source"], "events");
  EXPECT_EQ(t["trials"][0]["strides"], i["strides"].size());
}

TEST(LabsCommand, ResolutionExplainsItselfAndAssumptionsAreWarnings) {
  const auto r = runAspace("inspect --json " + data("c3d/btk/PiG_Motion-FlatFoot-Full.c3d"), "labs_r1");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json::parse(r.out);
  const auto& res = j["marker_set_resolution"];
  EXPECT_EQ(res["winner"]["name"], "plug-in-gait");
  EXPECT_EQ(res["winner"]["resolved"], 15);
  EXPECT_EQ(res["winner"]["joints"]["left_knee"], json::array({"LKNE"}));
  EXPECT_EQ(res["winner"]["joints"]["pelvis"], json::array({"LASI", "RASI", "LPSI", "RPSI"}));
  ASSERT_TRUE(res["runner_up"].is_object());
  EXPECT_NE(res["runner_up"]["name"], "plug-in-gait");
  EXPECT_GT(res["runner_up"]["resolved"].get<int>(), 0);
  EXPECT_EQ(res["scores"].size(), 17u);

  const auto amc = runAspace("inspect --json " + cmu("07_06.amc"), "labs_r2");
  ASSERT_EQ(amc.status, 0) << amc.err;
  const auto a = json::parse(amc.out);
  EXPECT_TRUE(a["rate_assumed"].get<bool>());
  ASSERT_TRUE(a.contains("warnings"));
  EXPECT_NE(a["warnings"].dump().find("120 Hz assumed"), std::string::npos);
  const auto given = json::parse(runAspace("inspect --json --rate 120 " + cmu("07_06.amc"), "labs_r3").out);
  EXPECT_FALSE(given["rate_assumed"].get<bool>());
  EXPECT_EQ(given.value("warnings", json::array()).dump().find("assumed"), std::string::npos);
}

TEST(LabsCommand, UnknownLabelsNeedAFileAndWorkWithOneOnEveryCommand) {
  const UnknownLab& lab = unknownLab();
  // No preset: inspect names what is missing and how to write the file; train says why.
  const auto none = runAspace("inspect --json " + lab.c3d, "labs_u1");
  ASSERT_EQ(none.status, 0) << none.err;
  const auto n = json::parse(none.out);
  EXPECT_TRUE(n["marker_set"].is_null());
  EXPECT_EQ(n["joints_missing"].size(), 15u);
  EXPECT_NE(n["warnings"].dump().find("marker-set suggest"), std::string::npos);
  const auto refused = runAspace("train " + lab.c3d + " -o " + temp("none.aspace"), "labs_u2");
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("--marker-set"), std::string::npos) << refused.err;

  // With the file: inspect, train, evaluate and compare all read it.
  const auto with = json::parse(runAspace("inspect --json --marker-set " + lab.set + " " + lab.c3d, "labs_u3").out);
  EXPECT_EQ(with["marker_set"], "unknown-lab");
  EXPECT_EQ(with["joints_missing"].size(), 0u);
  const auto train = runAspace("train --json --marker-set " + lab.set + " " + lab.c3d + " -o " + temp("lab.aspace"), "labs_u4");
  ASSERT_EQ(train.status, 0) << train.err;
  const auto t = json::parse(train.out);
  EXPECT_TRUE(t["trials"][0]["usable"].get<bool>());
  EXPECT_EQ(t["trials"][0]["marker_set"], "unknown-lab");
  EXPECT_EQ(t["marker_sets"], json::array({"unknown-lab"}));
  const auto eval = runAspace("evaluate --json --model " + cmuModel() + " --marker-set " + lab.set + " " + lab.c3d, "labs_u5");
  ASSERT_EQ(eval.status, 0) << eval.err;
  const auto e = json::parse(eval.out);
  EXPECT_EQ(e["marker_set"], "unknown-lab");
  EXPECT_EQ(e["variant"], "full");
  EXPECT_GT(e["frames_scored"].get<int>(), 0);
  const auto cmp = runAspace("compare --json --model " + cmuModel() + " --marker-set " + lab.set + " --a " + lab.c3d +
                                 " --b " + lab.c3d + " -o " + temp("cmp"),
                             "labs_u6");
  ASSERT_EQ(cmp.status, 0) << cmp.err;
  const auto c = json::parse(cmp.out);
  EXPECT_EQ(c["variant"], "full-body-37");
  EXPECT_EQ(c["performers"]["a"]["strides_synchronised"].get<int>(), 2) << cmp.out.substr(0, 400);
}

TEST(LabsCommand, SuggestWritesAStarterFileThatReadsBack) {
  const std::string out = temp("gait_suggest.json");
  std::filesystem::remove(out);
  const auto s = runAspace("marker-set suggest " + data("c3d/btk/Gait.c3d") + " --out " + out, "labs_s1");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.out.find("14 of 15 joints defined"), std::string::npos) << s.out;
  const json f = json::parse(slurp(out));
  EXPECT_TRUE(f["joints"].contains("left_knee"));
  EXPECT_TRUE(f["candidates"].contains("head"));  // no head marker in the file: left to fill in
  EXPECT_EQ(f["suggested_from"]["left_knee"], "helen-hayes");
  const auto again = runAspace("marker-set suggest " + data("c3d/btk/Gait.c3d") + " --out " + out, "labs_s2");
  EXPECT_EQ(again.status, 1);  // no silent overwrite
  const auto used = json::parse(runAspace("inspect --json --marker-set " + out + " " + data("c3d/btk/Gait.c3d"), "labs_s3").out);
  EXPECT_EQ(used["joints_missing"], json::array({"head"}));
  EXPECT_EQ(used["strides"].size(), json::parse(runAspace("inspect --json " + data("c3d/btk/Gait.c3d"), "labs_s4").out)["strides"].size());
}

TEST(LabsCommand, BadMarkerSetFilesAreErrorsNamingTheEntry) {
  const std::string bad = temp("bad_set.json");
  std::ofstream(bad) << R"({"name": "bad", "joints": {"left_knee": "KNEE", "right_knee": "KNEE"}})";
  for (const std::string& cmd : std::vector<std::string>{"inspect", "train", "evaluate --model " + cmuModel()}) {
    const auto r = runAspace(cmd + " --marker-set " + bad + " " + data("c3d/btk/Gait.c3d") +
                                 (cmd == "train" ? " -o " + temp("bad.aspace") : ""),
                             "labs_b1");
    EXPECT_EQ(r.status, 1) << cmd;
    EXPECT_NE(r.err.find("error: " + bad + ": label \"KNEE\" maps to two joints: left_knee and right_knee"),
              std::string::npos)
        << cmd << ": " << r.err;
  }
  const auto missing = runAspace("inspect --marker-set no-such-set " + data("c3d/btk/Gait.c3d"), "labs_b2");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("neither a preset (plug-in-gait, "), std::string::npos) << missing.err;
}

TEST(LabsCommand, LowerBodyRecordingsAreTrackedWithTheLowerBodyTwin) {
  const std::string lower = data("c3d/c3d.org/sample03/gait-pig.c3d");  // Plug-in Gait lower body
  const auto e = runAspace("evaluate --json --model " + cmuModel() + " " + lower, "labs_v1");
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_EQ(json::parse(e.out)["variant"], "lower");
  const auto show = json::parse(runAspace("model show --json " + cmuModel(), "labs_v2").out);
  ASSERT_EQ(show["variants"].size(), 1u);
  EXPECT_EQ(show["variants"][0]["variant"], "lower-body-16");
  // A full-body model without its twin says what is missing and which train would serve.
  const std::string alone = temp("full_only.aspace");
  ASSERT_EQ(runAspace("train --no-lower-twin -o " + alone + " " + join(subject7()), "labs_v3").status, 0);
  const auto refused = runAspace("evaluate --json --model " + alone + " " + lower, "labs_v4");
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("missing joints: thorax, left_shoulder"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--variant lower"), std::string::npos) << refused.err;
}

// docs/compatibility.md is the output of `aspace compat data`: regenerated and compared.
TEST(CompatCommand, TableMatchesDocs) {
  const auto r = runAspace("compat " + std::string(ASPACE_DATA_DIR) + " --markdown", "labs_compat");
  ASSERT_EQ(r.status, 0) << r.err;
  std::string expected = slurp(std::string(ASPACE_SOURCE_DIR) + "/docs/compatibility.md");
  // The command names the folder as given; the docs were generated with "data".
  std::string got = r.out;
  for (std::size_t at; (at = got.find(ASPACE_DATA_DIR)) != std::string::npos;) got.replace(at, std::string(ASPACE_DATA_DIR).size(), "data");
  EXPECT_EQ(got, expected) << "regenerate with: ./build/cli/aspace compat data --markdown --out docs/compatibility.md";
}
}  // namespace ASPACE_TEST_FILE
