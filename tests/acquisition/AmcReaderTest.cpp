// AmcReader/AsfSkeleton/ForwardKinematics on the CMU recordings in data/amc/cmu (checks from
// data/SOURCES.md), the FK convention on hand-computed skeletons, and errors on corrupted input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>

#include <unistd.h>

#include "aspace/acquisition/AmcReader.h"
#include "aspace/acquisition/AsfSkeleton.h"
#include "aspace/acquisition/ForwardKinematics.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TextParsing.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition;
using ::testing::HasSubstr;

namespace {
const std::string kCmu = std::string(ASPACE_DATA_DIR) + "/amc/cmu/";
constexpr double kUnit = 0.0254 / 0.45;  // metres per CMU length unit

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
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

/// |end - start| == length * unit for every bone at every frame.
void expectBoneLengthsPreserved(const Recording& r, const AsfSkeleton& s) {
  double worst = 0.0;
  for (int f = 0; f < r.frameCount(); ++f)
    for (std::size_t b = 0; b < s.bones().size(); ++b) {
      const auto& bone = s.bones()[b];
      const int parentMarker = bone.parent < 0 ? 0 : bone.parent + 1;
      const double measured = (r.markers.position(f, int(b) + 1) - r.markers.position(f, parentMarker)).norm();
      worst = std::max(worst, std::abs(measured - bone.length * s.metresPerUnit()));
    }
  std::printf("[ figure ] %s: largest bone length error %.2e m\n", r.file.c_str(), worst);
  EXPECT_LT(worst, 1e-12) << r.file;
}

/// Median height (units) of foot/toe end points while they are nearly still (< 2 units/s): stance.
double stanceFootHeight(const Recording& r) {
  std::vector<double> heights;
  for (const char* name : {"lfoot", "ltoes", "rfoot", "rtoes"}) {
    const int m = r.markers.indexOf(name);
    for (int f = 1; f < r.frameCount(); ++f) {
      const double speed = (r.markers.position(f, m) - r.markers.position(f - 1, m)).norm() / kUnit * r.rate();
      if (speed < 2.0) heights.push_back(r.markers.position(f, m).y() / kUnit);
    }
  }
  std::sort(heights.begin(), heights.end());
  return heights.empty() ? NAN : heights[heights.size() / 2];
}

const char* kChainAsf = R"(:version 1.10
:name chain
:units
  mass 1.0
  length 0.45
  angle deg
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name upper
     direction 1 0 0
     length 1
     axis 0 0 0 XYZ
    dof rx rz
    limits (-180 180)
           (-180 180)
  end
  begin
     id 2
     name lower
     direction 2 0 0
     length 2
     axis 0 0 90 XYZ
    dof rx
  end
:hierarchy
  begin
    root upper
    upper lower
  end
)";
}  // namespace

TEST(AmcReader, Cmu07_06Golden) {
  const Recording r = AmcReader::read(kCmu + "07_06.amc");
  EXPECT_EQ(r.format, "amc");
  EXPECT_EQ(r.units, "in/0.45");
  EXPECT_EQ(r.declared_up_axis, 'y');
  EXPECT_EQ(r.rate(), 120.0);
  EXPECT_EQ(r.frameCount(), 417);
  EXPECT_EQ(r.first_frame, 1);
  EXPECT_EQ(r.markers.markerCount(), 31);  // root + 30 bones
  EXPECT_EQ(r.markers.labels[0], "root");
  EXPECT_NE(r.markers.indexOf("lhipjoint"), -1);  // dummy bone without dof still has an end
  // CMU AMC files state no rate: 120 Hz is assumed, and said.
  EXPECT_TRUE(r.rate_assumed);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("120 Hz assumed"), std::string::npos) << r.warnings[0];
  EXPECT_EQ((r.markers.missing != 0).count(), 0);
  // Root = the AMC translation (root position 0 0 0): frame 1 "root 7.5514 15.923 -40.3324 ...".
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).x(), 7.5514 * kUnit);
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).y(), 15.923 * kUnit);
  EXPECT_DOUBLE_EQ(r.markers.position(0, 0).z(), -40.3324 * kUnit);
  // Frame 417: "root 9.57162 17.397 35.6713 ...".
  EXPECT_DOUBLE_EQ(r.markers.position(416, 0).z(), 35.6713 * kUnit);
  // SOURCES.md: the root travels 76.4 units (about 4.3 m) along +Z in a straight line.
  const Eigen::Vector3d travel = (r.markers.position(416, 0) - r.markers.position(0, 0)) / kUnit;
  std::printf("[ figure ] 07_06 root travel %.2f %.2f %.2f units = %.3f m\n", travel.x(), travel.y(), travel.z(),
              travel.norm() * kUnit);
  EXPECT_NEAR(travel.z(), 76.4, 0.5);
  EXPECT_LT(std::abs(travel.x()), 3.0);
  EXPECT_NEAR(travel.z() * kUnit, 4.3, 0.05);
  expectBoneLengthsPreserved(r, AsfSkeleton::read(kCmu + "07.asf"));
}

TEST(AmcReader, BoneLengthsPreservedAtEveryFrame) {
  for (const auto& [amc, asf] : {std::pair{"02_01.amc", "02.asf"}, {"07_06.amc", "07.asf"}, {"35_03.amc", "35.asf"}}) {
    const Recording r = AmcReader::read(kCmu + amc, kCmu + asf);
    expectBoneLengthsPreserved(r, AsfSkeleton::read(kCmu + asf));
  }
}

TEST(AmcReader, StanceFootNearFloorAndWrongSkeletonDetectable) {
  const Recording right = AmcReader::read(kCmu + "02_01.amc", kCmu + "02.asf");
  EXPECT_EQ(right.frameCount(), 343);
  // SOURCES.md: with 02.asf stance foot/toe end points sit at y of about 0.6-0.75 units.
  const double height = stanceFootHeight(right);
  EXPECT_GT(height, 0.6);
  EXPECT_LT(height, 0.75);
  // With 12.asf they float about 1.4 units higher (y about 2.0-2.3).
  const Recording wrong = AmcReader::read(kCmu + "02_01.amc", kCmu + "12.asf");
  const double wrongHeight = stanceFootHeight(wrong);
  std::printf("[ figure ] 02_01 median stance foot/toe height: 02.asf %.3f units, 12.asf %.3f units\n", height,
              wrongHeight);
  EXPECT_GT(wrongHeight - height, 1.2);
  EXPECT_GT(wrongHeight, 2.0);
  EXPECT_LT(wrongHeight, 2.45);
}

TEST(AmcReader, Cmu35_03RootTravel) {
  const Recording r = AmcReader::read(kCmu + "35_03.amc");
  EXPECT_EQ(r.frameCount(), 427);
  const Eigen::Vector3d travel = (r.markers.position(426, 0) - r.markers.position(0, 0)) / kUnit;
  std::printf("[ figure ] 35_03 root travel along z %.2f units\n", travel.z());
  EXPECT_NEAR(travel.z(), 79.0, 0.5);  // SOURCES.md: 79.0 units along +Z
}

TEST(AmcReader, FindsSkeletonBySubjectStem) {
  EXPECT_EQ(std::filesystem::path(AmcReader::findSkeleton(kCmu + "07_06.amc")).filename(), "07.asf");
  EXPECT_EQ(std::filesystem::path(AmcReader::findSkeleton(kCmu + "35_03.amc")).filename(), "35.asf");
}

TEST(ForwardKinematics, ConventionOnHandComputedChain) {
  const AsfSkeleton s = AsfSkeleton::parse(kChainAsf, "chain.asf");
  ASSERT_EQ(s.bones().size(), 2u);
  EXPECT_DOUBLE_EQ(s.metresPerUnit(), kUnit);
  ForwardKinematics fk(s);
  ASSERT_EQ(fk.poseSize(), 6 + 2 + 1);
  const double q = std::numbers::pi / 2;
  // upper: dof rx rz = 90, 90. rx acts first: x-axis direction unchanged, then rz turns it to +y.
  // lower: axis C = Rz(90); rx 0 -> it follows upper: direction +x turned by upper to +y.
  double pose[9] = {1, 2, 3, 0, 0, 0, q, q, 0};
  fk.compute(pose);
  EXPECT_TRUE(fk.rootPosition().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(fk.boneEnd(0).isApprox(Eigen::Vector3d(1, 3, 3), 1e-12));
  EXPECT_TRUE(fk.boneEnd(1).isApprox(Eigen::Vector3d(1, 5, 3), 1e-12));
  // lower alone: rx 90 about its local x = C x = global +y: direction +x goes to -z.
  double pose2[9] = {0, 0, 0, 0, 0, 0, 0, 0, q};
  fk.compute(pose2);
  EXPECT_TRUE(fk.boneEnd(0).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_LT((fk.boneEnd(1) - Eigen::Vector3d(1, 0, -2)).norm(), 1e-12);
  // Root rotation rz 90 turns the whole chain: rx ry rz order, RZ last.
  double pose3[9] = {0, 0, 0, 0, 0, q, 0, 0, 0};
  fk.compute(pose3);
  EXPECT_LT((fk.boneEnd(1) - Eigen::Vector3d(0, 3, 0)).norm(), 1e-12);
}

TEST(AmcReader, ParseAgainstSkeletonInMemory) {
  const AsfSkeleton s = AsfSkeleton::parse(kChainAsf, "chain.asf");
  const Recording r = AmcReader::parse(":FULLY-SPECIFIED\n:DEGREES\n# rate 60\n7\nroot 1 2 3 0 0 0\nupper 90 90\n"
                                       "lower 0\n8\nroot 1 2 3 0 0 90\nupper 0 0\nlower 0\n",
                                       "chain.amc", s);
  EXPECT_EQ(r.rate(), 60.0);
  EXPECT_EQ(r.first_frame, 7);
  ASSERT_EQ(r.frameCount(), 2);
  EXPECT_LT((r.markers.position(0, 2) / kUnit - Eigen::Vector3d(1, 5, 3)).norm(), 1e-12);
  EXPECT_LT((r.markers.position(1, 2) / kUnit - Eigen::Vector3d(1, 5, 3)).norm(), 1e-12);
  const Recording radians =
      AmcReader::parse(":RADIANS\n1\nroot 0 0 0 0 0 1.5707963267948966\nupper 0 0\nlower 0\n", "rad.amc", s);
  EXPECT_LT((radians.markers.position(0, 2) / kUnit - Eigen::Vector3d(0, 3, 0)).norm(), 1e-12);
}

TEST(AmcReader, Errors) {
  const AsfSkeleton s = AsfSkeleton::read(kCmu + "07.asf");
  const std::string amc = readTextFile(kCmu + "07_06.amc");
  auto amcError = [&](const std::string& text) { return errorOf([&] { AmcReader::parse(text, "x.amc", s); }); };
  EXPECT_THAT(amcError(""), HasSubstr("x.amc: empty file"));
  EXPECT_THAT(amcError(":FULLY-SPECIFIED\n:DEGREES\n"), HasSubstr("x.amc: truncated: no frames"));
  EXPECT_THAT(amcError(replaced(amc, "lowerback -2.60946", "lowrback -2.60946")),
              HasSubstr("x.amc: line 6: bone \"lowrback\" is not in the skeleton"));
  EXPECT_THAT(amcError(replaced(amc, "lowerback -2.60946 -0.102232 1.55785", "lowerback -2.60946 -0.102232")),
              HasSubstr("x.amc: line 6: expected 3 values for lowerback, found 2"));
  EXPECT_THAT(amcError(replaced(amc, "lowerback -2.60946", "lowerback -2.6O946")),
              HasSubstr("x.amc: line 6: expected a number for lowerback, found \"-2.6O946\""));
  EXPECT_THAT(amcError(amc.substr(0, amc.rfind("lfemur"))), HasSubstr("frame 417 lacks lfemur"));
  EXPECT_THAT(amcError(replaced(amc, "\n2\n", "\n1000000000000\n")), HasSubstr("frame number out of range"));
  EXPECT_THAT(amcError(replaced(amc, ":DEGREES", ":SAMPLES-PER-SECOND 0")), HasSubstr("x.amc: line 3: expected a positive rate"));
  EXPECT_THAT(amcError(replaced(amc, ":DEGREES", "garbage here")), HasSubstr("line 3: expected a frame number or a :KEYWORD"));

  // Missing skeleton: an AMC alone in a directory.
  const auto dir = std::filesystem::temp_directory_path() / ("aspace_amc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kCmu + "07_06.amc", dir / "07_06.amc", std::filesystem::copy_options::overwrite_existing);
  const std::string lonely = (dir / "07_06.amc").string();
  EXPECT_THAT(errorOf([&] { AmcReader::read(lonely); }), HasSubstr(lonely + ": no ASF skeleton found (tried "));
  EXPECT_THAT(errorOf([&] { AmcReader::read(lonely, (dir / "none.asf").string()); }), HasSubstr("none.asf: no such file"));
  std::filesystem::remove_all(dir);
  EXPECT_THAT(errorOf([&] { AmcReader::read(kCmu + "nope_01.amc"); }), HasSubstr("nope_01.amc: no such file"));
}

TEST(AsfSkeleton, Errors) {
  const std::string asf = readTextFile(kCmu + "07.asf");
  auto asfError = [&](const std::string& text) { return errorOf([&] { AsfSkeleton::parse(text, "x.asf"); }); };
  EXPECT_THAT(asfError(""), HasSubstr("x.asf: empty file"));
  EXPECT_THAT(asfError(asf.substr(0, asf.find(":hierarchy"))), HasSubstr("x.asf: expected a :hierarchy section"));
  EXPECT_THAT(asfError(asf.substr(0, asf.find("name lfemur"))), HasSubstr("has no 'end'"));
  EXPECT_THAT(asfError(replaced(asf, "lhipjoint lfemur", "lhipjoint lfemr")),
              HasSubstr("hierarchy names bone \"lfemr\" that :bonedata does not define"));
  EXPECT_THAT(asfError(replaced(asf, "lhipjoint lfemur", "lhipjoint")), HasSubstr("bone lfemur is not reachable from root"));
  EXPECT_THAT(asfError(replaced(asf, "dof rx ry rz", "dof rx ry rq")), HasSubstr("expected dof tokens rx ry rz tx ty tz l, found \"rq\""));
  EXPECT_THAT(asfError(replaced(asf, "length 0.45", "length abc")), HasSubstr("line 7: expected a number for length"));
  EXPECT_THAT(asfError(replaced(asf, "axis XYZ", "axis XXZ")), HasSubstr("expected an axis order such as XYZ"));
  EXPECT_THAT(asfError("just some text\n"), HasSubstr("expected :root and :bonedata sections"));
}

TEST(AmcReader, RadianSkeletonAndSamplesPerSecond) {
  // The same chain with `angle rad` (axis of "lower" 90 deg written in radians) must pose identically.
  std::string radiansAsf = replaced(kChainAsf, "angle deg", "angle rad");
  radiansAsf = replaced(radiansAsf, "axis 0 0 90 XYZ", "axis 0 0 1.5707963267948966 XYZ");
  const AsfSkeleton deg = AsfSkeleton::parse(kChainAsf, "deg.asf");
  const AsfSkeleton rad = AsfSkeleton::parse(radiansAsf, "rad.asf");
  EXPECT_FALSE(rad.anglesInDegrees());
  EXPECT_TRUE(rad.bones()[1].axis.isApprox(deg.bones()[1].axis, 1e-15));
  // AMC values follow :RADIANS/:DEGREES of the AMC; the rate follows :SAMPLES-PER-SECOND.
  const Recording r = AmcReader::parse(":SAMPLES-PER-SECOND 100\n:RADIANS\n1\nroot 0 0 0 0 0 0\nupper 0 0\nlower 1.5707963267948966\n",
                                       "vicon.amc", rad);
  EXPECT_EQ(r.rate(), 100.0);
  EXPECT_LT((r.markers.position(0, 2) / kUnit - Eigen::Vector3d(1, 0, -2)).norm(), 1e-12);
}
}  // namespace ASPACE_TEST_FILE
