#include "aspace/acquisition/MarkerSetFile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/MarkerSetCatalog.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::acquisition::MarkerSetFile;
using aspace::acquisition::ReadError;
using aspace::analysis::Joint;

TEST(MarkerSetFile, ParsesAllAlternativeForms) {
  const auto s = MarkerSetFile::parse(R"({"name": "lab", "description": "d", "joints": {
      "pelvis": [["LASI", "RASI", "SACR"], ["LASI", "RASI", "LPSI", "RPSI"]],
      "left_hip": [{"LASI": 0.71, "RASI": 0.05, "SACR": 0.24}],
      "left_knee": "LKNE",
      "right_knee": ["RKNE"],
      "right_hip": {"RASI": 3, "LASI": 1}}})",
                                      "lab.json");
  EXPECT_EQ(s.name(), "lab");
  EXPECT_EQ(s.description(), "d");
  ASSERT_EQ(s.definitions(Joint::Pelvis).size(), 2u);
  EXPECT_EQ(s.definitions(Joint::Pelvis)[1].size(), 4u);
  ASSERT_EQ(s.definitions(Joint::LeftHip).size(), 1u);
  EXPECT_DOUBLE_EQ(s.definitions(Joint::LeftHip)[0][0].weight, 0.71);
  ASSERT_EQ(s.definitions(Joint::LeftKnee).size(), 1u);
  EXPECT_EQ(s.definitions(Joint::LeftKnee)[0][0].label, "LKNE");
  EXPECT_EQ(s.definitions(Joint::RightKnee)[0][0].label, "RKNE");
  EXPECT_EQ(s.definitions(Joint::RightHip)[0].size(), 2u);
  EXPECT_FALSE(s.defines(Joint::Head));
}

TEST(MarkerSetFile, BindsToARealRecording) {
  const auto s = MarkerSetFile::parse(R"({"name": "pig-knees", "joints": {
      "pelvis": ["LASI", "RASI", "SACR"], "left_knee": "LKNE", "right_knee": "RKNE"}})",
                                      "k.json");
  const auto r = aspace::acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/c3d/c3d.org/sample03/gait-pig.c3d");
  const auto c = aspace::analysis::MarkerSetCatalog::use(s, r.markers);
  EXPECT_EQ(c.resolved, 3);  // labels "A22:LASI" etc. match through the subject prefix
}

TEST(MarkerSetFile, ErrorsNameTheFileAndTheProblem) {
  auto message = [](const std::string& text) {
    try {
      MarkerSetFile::parse(text, "set.json");
    } catch (const ReadError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("{").rfind("set.json: invalid JSON", 0), 0u);
  // A number beyond double range is invalid JSON too, not an escaping library exception (fuzzer find).
  EXPECT_EQ(message(R"({"name": "x", "joints": {"head": [{"A": 20e0666666666}]}})").rfind("set.json: invalid JSON", 0), 0u);
  EXPECT_EQ(message("[]"), "set.json: expected a JSON object at the top level, found array");
  EXPECT_EQ(message(R"({"joints": {}})"), "set.json: expected a string \"name\"");
  EXPECT_EQ(message(R"({"name": "x"})"), "set.json: expected an object \"joints\" mapping joint names to marker lists");
  EXPECT_NE(message(R"({"name": "x", "joints": {"knee": "LKNE"}})").find("unknown joint \"knee\""), std::string::npos);
  EXPECT_EQ(message(R"({"name": "x", "joints": {"head": [{"A": -1}]}})"),
            "set.json: joint \"head\": expected weights with a positive sum, found -1");
  EXPECT_EQ(message(R"({"name": "x", "joints": {"head": [{"A": 0}]}})"),
            "set.json: joint \"head\": expected weights with a positive sum, found 0");
  EXPECT_EQ(message(R"({"name": "x", "joints": {"head": 3}})"),
            "set.json: joint \"head\": expected a label, a list of labels or an object label -> weight, found number");
  EXPECT_EQ(message(R"({"name": "x", "joints": {"head": [[1]]}})"),
            "set.json: joint \"head\": expected a marker label (string) in the list, found number");
  EXPECT_EQ(message(R"({"name": "x", "joints": {"head": []}})"),
            "set.json: joint \"head\": expected at least one marker in an alternative, found none");
  EXPECT_THROW(MarkerSetFile::read("/nonexistent/set.json"), ReadError);
}

TEST(MarkerSetFile, ContradictionsNameTheEntry) {
  auto message = [](const std::string& text) {
    try {
      MarkerSetFile::parse(text, "set.json");
    } catch (const ReadError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"name": "x", "joints": {"left_knee": "KNE", "right_knee": ["KNE"]}})"),
            "set.json: label \"KNE\" maps to two joints: left_knee and right_knee");
  EXPECT_EQ(message(R"({"name": "x", "joints": {"left_knee": "RKNE"}})"),
            "set.json: joint \"left_knee\": every label of the alternative is a right-side marker (RKNE) for a left joint");
  EXPECT_EQ(message(R"({"name": "x", "joints": {"pelvis": ["LASI", "RASI", "L.ASI"]}})"),
            "set.json: joint \"pelvis\": label \"L.ASI\" given twice in one alternative (as \"LASI\")");
  EXPECT_EQ(message(R"({"name": "x", "joints": {"head": "A", "head": "B"}})"),
            "set.json: key \"head\" given twice in one object");
  EXPECT_EQ(message(R"({"name": "", "joints": {}})"), "set.json: expected a non-empty \"name\"");
  EXPECT_EQ(message(R"({"name": "x", "kind": "bones", "joints": {}})"),
            "set.json: \"kind\": expected markers, bone-ends or joint-origins, found \"bones\"");
  EXPECT_EQ(message(R"({"name": "x", "joints": {"head": ""}})"),
            "set.json: joint \"head\": expected a marker label, found the empty label \"\"");
  // An extrapolation (negative weight, positive sum) is a definition, not a contradiction.
  EXPECT_EQ(message(R"({"name": "x", "joints": {"left_hip": {"LTH1": 1.5, "LSK1": -0.5}}})"), "no error");
}

TEST(MarkerSetFile, WritesWhatItReads) {
  const auto* pig = aspace::analysis::MarkerSetCatalog::find("plug-in-gait");
  ASSERT_NE(pig, nullptr);
  const std::string text = MarkerSetFile::write(*pig, {{"candidates", nlohmann::json::object()}});
  const auto back = MarkerSetFile::parse(text, "pig.json");
  EXPECT_EQ(back.name(), "plug-in-gait");
  for (int j = 0; j < aspace::analysis::kLandmarkCount; ++j) {
    const auto joint = static_cast<Joint>(j);
    ASSERT_EQ(back.definitions(joint).size(), pig->definitions(joint).size()) << j;
    for (std::size_t a = 0; a < pig->definitions(joint).size(); ++a) {
      // Objects are written sorted by label: compare as sets of (label, weight).
      auto sorted = [](aspace::analysis::MarkerSet::Definition d) {
        std::sort(d.begin(), d.end(), [](const auto& x, const auto& y) { return x.label < y.label; });
        return d;
      };
      const auto x = sorted(back.definitions(joint)[a]), y = sorted(pig->definitions(joint)[a]);
      ASSERT_EQ(x.size(), y.size());
      for (std::size_t k = 0; k < x.size(); ++k) {
        EXPECT_EQ(x[k].label, y[k].label);
        EXPECT_DOUBLE_EQ(x[k].weight, y[k].weight);
      }
    }
  }
  const auto cmu = MarkerSetFile::parse(MarkerSetFile::write(*aspace::analysis::MarkerSetCatalog::find("cmu-asf"), {}), "c");
  EXPECT_EQ(cmu.kind(), aspace::analysis::LabelKind::BoneEnds);
}
}  // namespace ASPACE_TEST_FILE
