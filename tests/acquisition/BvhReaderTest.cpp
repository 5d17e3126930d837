// BvhReader on data/bvh/cmu/131_01.bvh (golden values from the file), the channel-order
// convention on a hand-computed hierarchy, and errors on corrupted copies.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>

#include "aspace/acquisition/BvhReader.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TextParsing.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition;
using ::testing::HasSubstr;

namespace {
const std::string kBvh = std::string(ASPACE_DATA_DIR) + "/bvh/cmu/131_01.bvh";
constexpr double kUnit = 0.0254 / 0.45;

std::string errorOf(const std::string& text) {
  try {
    BvhReader::parse(text, "x.bvh");
  } catch (const ReadError& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// Root translates; "arm" rotates with channels Zrotation Xrotation (Rz * Rx); "hand" is fixed.
const char* kArm = R"(HIERARCHY
ROOT base
{
  OFFSET 1 0 0
  CHANNELS 3 Xposition Yposition Zposition
  JOINT arm
  {
    OFFSET 0 1 0
    CHANNELS 2 Zrotation Xrotation
    JOINT hand {
      OFFSET 0 2 0
      End Site
      {
        OFFSET 0 0 3
      }
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.01
0 0 0 0 0
10 20 30 90 90
)";
}  // namespace

TEST(BvhReader, Cmu131_01Golden) {
  const Recording r = BvhReader::read(kBvh);
  EXPECT_EQ(r.format, "bvh");
  EXPECT_EQ(r.units, "in/0.45");
  EXPECT_EQ(r.declared_up_axis, 'y');
  EXPECT_EQ(r.frameCount(), 994);
  EXPECT_EQ(r.rate(), 120.0);  // Frame Time .0083333
  EXPECT_EQ(r.markers.markerCount(), 31 + 7);  // 31 joints + 7 End Sites
  EXPECT_EQ(r.markers.labels[0], "Hips");
  EXPECT_EQ(r.markers.labels[6], "LeftToe_end");
  EXPECT_EQ(r.markers.labels.back(), "RThumb_end");
  EXPECT_TRUE(r.warnings.empty());
  // Frame 1 starts "5.2300 16.9002 -33.8986": the Hips position (OFFSET 0 0 0).
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).x(), 5.2300 * kUnit);
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).y(), 16.9002 * kUnit);
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).z(), -33.8986 * kUnit);
  EXPECT_EQ((r.markers.missing != 0).count(), 0);
}

TEST(BvhReader, SegmentLengthsConstant) {
  const Recording r = BvhReader::read(kBvh);
  const int knee = r.markers.indexOf("LeftKnee"), hip = r.markers.indexOf("LeftHip");
  // LeftKnee OFFSET 2.49329 -6.85026 0: the thigh.
  const double thigh = std::hypot(2.49329, -6.85026) * kUnit;
  double worstThigh = 0.0, worstAny = 0.0;
  for (int f = 0; f < r.frameCount(); ++f) {
    worstThigh = std::max(worstThigh, std::abs((r.markers.position(f, knee) - r.markers.position(f, hip)).norm() - thigh));
  }
  EXPECT_LT(worstThigh, 1e-12);
  const std::vector<std::pair<std::string, std::string>> chains = {
      {"LeftAnkle", "LeftToe"}, {"RightKnee", "RightAnkle"}, {"Neck", "Head"}, {"LeftElbow", "LeftWrist"}, {"Head", "Head_end"}};
  for (const auto& [a, b] : chains) {
    const int ia = r.markers.indexOf(a), ib = r.markers.indexOf(b);
    ASSERT_GE(ia, 0);
    ASSERT_GE(ib, 0);
    const double rest = (r.markers.position(0, ib) - r.markers.position(0, ia)).norm();
    EXPECT_GT(rest, 0.0) << a;
    for (int f = 0; f < r.frameCount(); ++f)
      worstAny = std::max(worstAny, std::abs((r.markers.position(f, ib) - r.markers.position(f, ia)).norm() - rest));
  }
  std::printf("[ figure ] 131_01.bvh largest segment length change %.2e m\n", std::max(worstThigh, worstAny));
  EXPECT_LT(worstAny, 1e-12);
}

TEST(BvhReader, ChannelOrderConventionHandComputed) {
  const Recording r = BvhReader::parse(kArm, "arm.bvh");
  EXPECT_EQ(r.rate(), 100.0);
  ASSERT_EQ(r.frameCount(), 2);
  ASSERT_EQ(r.markers.labels, (std::vector<std::string>{"base", "arm", "hand", "hand_end"}));
  auto at = [&](int f, int m) { return Eigen::Vector3d(r.markers.position(f, m) / kUnit); };
  EXPECT_LT((at(0, 0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((at(0, 2) - Eigen::Vector3d(1, 3, 0)).norm(), 1e-12);
  EXPECT_LT((at(0, 3) - Eigen::Vector3d(1, 3, 3)).norm(), 1e-12);
  // Frame 2: base at (11, 20, 30); arm R = Rz(90) * Rx(90): hand offset (0,2,0) -> Rx: (0,0,2) -> Rz: (0,0,2);
  // end offset (0,0,3) -> Rx: (0,-3,0) -> Rz: (3,0,0).
  EXPECT_LT((at(1, 1) - Eigen::Vector3d(11, 21, 30)).norm(), 1e-12);
  EXPECT_LT((at(1, 2) - Eigen::Vector3d(11, 21, 32)).norm(), 1e-12);
  EXPECT_LT((at(1, 3) - Eigen::Vector3d(14, 21, 32)).norm(), 1e-12);
}

TEST(BvhReader, Errors) {
  const std::string full = readTextFile(kBvh);
  EXPECT_THAT(errorOf(""), HasSubstr("x.bvh: empty file"));
  EXPECT_THAT(errorOf("HIERARCH\n"), HasSubstr("x.bvh: line 1: expected HIERARCHY"));
  EXPECT_THAT(errorOf(full.substr(0, full.find("MOTION"))), HasSubstr("truncated: no MOTION"));
  EXPECT_THAT(errorOf(full.substr(0, full.size() / 2)), HasSubstr("truncated: Frames: 994 but only"));
  EXPECT_THAT(errorOf(replaced(full, "Frames: 994", "Frames: 1000000000000")),
              HasSubstr("truncated: Frames: 1000000000000 but only 994 frame lines"));
  EXPECT_THAT(errorOf(replaced(full, "5.2300 16.9002", "5.2300")), HasSubstr("line 188: expected 96 channel values, found 95"));
  EXPECT_THAT(errorOf(replaced(full, "5.2300 16.9002", "5.2300 16.9OO2")),
              HasSubstr("line 188: expected a number for a channel value, found \"16.9OO2\""));
  EXPECT_THAT(errorOf(replaced(full, "CHANNELS 3 Zrotation", "CHANNELS 1000000000000 Zrotation")),
              HasSubstr("line 9: expected 0 to 6 channels"));
  EXPECT_THAT(errorOf(replaced(full, "CHANNELS 3 Zrotation Yrotation Xrotation", "CHANNELS 3 Zrotation Yrotation Qrotation")),
              HasSubstr("line 9: expected a channel name"));
  EXPECT_THAT(errorOf(replaced(full, "Frame Time: .0083333", "Frame Time: 0")), HasSubstr("positive Frame Time"));
  EXPECT_THAT(errorOf(replaced(full, "OFFSET 1.24777 -1.64261 0.71711", "OFFSET 1.24777 -1.64261")),
              HasSubstr("line 12: expected 3 OFFSET values, found 2"));
  EXPECT_THAT(errorOf(replaced(full, "\t}\r\n\tJOINT RHipJoint", "\tJOINT RHipJoint")), HasSubstr("MOTION before the hierarchy's braces are closed"));
  EXPECT_THAT(errorOf(replaced(full, "MOTION", "}\nMOTION")), HasSubstr("unbalanced '}'"));
}

TEST(BvhReader, MissingFile) {
  try {
    BvhReader::read("/nonexistent/a.bvh");
    FAIL();
  } catch (const ReadError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/a.bvh: no such file"));
  }
}
}  // namespace ASPACE_TEST_FILE
