// ClinicalAngles: the Cardan decompositions and the clinical sign of every channel on segment
// frames built from single, known rotations (each movement named in docs/kinematics.md gives a
// positive value of exactly its size and nothing else), and the direction-of-progression frame.
#include "aspace/analysis/ClinicalAngles.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using S = SegmentFrames::Segment;
using C = ClinicalChannel;

Eigen::Matrix3d rot(int axis, double degrees) {
  return Eigen::AngleAxisd(degrees * kDeg, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

SegmentFrames neutral() {
  SegmentFrames f;
  for (int s = 0; s < S::kCount; ++s) f.set(static_cast<S>(s), Eigen::Matrix3d::Identity());
  return f;
}

std::array<double, kClinicalChannelCount> anglesOf(const SegmentFrames& f) {
  std::array<double, kClinicalChannelCount> out;
  clinicalAngles(f, out.data());
  return out;
}

// Only `channel` is non-zero, and it equals `expected`.
void expectOnly(const SegmentFrames& f, C channel, double expected) {
  const auto a = anglesOf(f);
  for (int c = 0; c < kClinicalChannelCount; ++c)
    EXPECT_NEAR(a[c], c == static_cast<int>(channel) ? expected : 0.0, 1e-9) << clinicalChannelName(c);
}

}  // namespace

TEST(ClinicalAngles, NeutralIsZero) {
  const auto a = anglesOf(neutral());
  for (double v : a) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(ClinicalAngles, CardanRoundTrip) {
  const Eigen::Matrix3d p = rot(2, 25) * rot(0, -7);
  const Eigen::Matrix3d yxz = rot(1, 31) * rot(0, -12) * rot(2, 17);
  const Eigen::Vector3d a = cardanYXZ(p, p * yxz) / kDeg;
  EXPECT_NEAR(a(0), 31, 1e-9);
  EXPECT_NEAR(a(1), -12, 1e-9);
  EXPECT_NEAR(a(2), 17, 1e-9);
  const Eigen::Matrix3d yzx = rot(1, -22) * rot(2, 9) * rot(0, 4);
  const Eigen::Vector3d b = cardanYZX(p, p * yzx) / kDeg;
  EXPECT_NEAR(b(0), -22, 1e-9);
  EXPECT_NEAR(b(1), 9, 1e-9);
  EXPECT_NEAR(b(2), 4, 1e-9);
}

// Hip flexion: the knee moves forward, so the thigh's knee-to-hip axis (Z) tilts backwards.
TEST(ClinicalAngles, HipSignsAreClinicalOnBothSides) {
  for (int side = 0; side < 2; ++side) {
    const S thigh = side ? S::RightThigh : S::LeftThigh;
    const double lateral = side ? -1.0 : 1.0;  // +Y is the left side's lateral direction
    const int base = side ? 9 : 0;
    SegmentFrames f = neutral();
    // The whole leg distal to the thigh turns with it, so only the hip changes.
    const std::array<S, 4> left = {S::LeftThigh, S::LeftShank, S::LeftKneeShank, S::LeftFoot};
    const std::array<S, 4> right = {S::RightThigh, S::RightShank, S::RightKneeShank, S::RightFoot};
    auto moveLeg = [&](const Eigen::Matrix3d& r) {
      for (S s : side ? right : left) f.axes[s] = r;
    };
    moveLeg(rot(1, -30));
    auto a = anglesOf(f);
    EXPECT_NEAR(a[base + 0], 30, 1e-9) << "flexion";
    // Adduction: the knee moves medially, Z tilts laterally.
    f = neutral();
    moveLeg(rot(0, -lateral * 10));
    a = anglesOf(f);
    EXPECT_NEAR(a[base + 1], 10, 1e-9) << "adduction";
    EXPECT_NEAR(a[base + 0], 0, 1e-9);
    // Internal rotation: the thigh's anterior axis turns medially.
    f = neutral();
    f.axes[thigh] = rot(2, -lateral * 15);
    f.axes[side ? S::RightKneeShank : S::LeftKneeShank] = f.axes[thigh];
    a = anglesOf(f);
    EXPECT_NEAR(a[base + 2], 15, 1e-9) << "internal rotation";
  }
}

TEST(ClinicalAngles, KneeAnkleAndFootSigns) {
  SegmentFrames f = neutral();
  // Knee flexion: the shank's ankle-to-knee axis tilts forwards relative to the thigh.
  f.axes[S::LeftKneeShank] = rot(1, 40);
  expectOnly(f, C::LeftKneeFlexion, 40);
  // Right knee varus: the ankle moves medially (+Y for the right leg), the shank's Z tilts laterally (-Y).
  f = neutral();
  f.axes[S::RightKneeShank] = rot(0, 6);
  expectOnly(f, C::RightKneeAbduction, 6);
  // Dorsiflexion: the foot's toe axis (X) tilts up relative to the shank.
  f = neutral();
  f.axes[S::LeftFoot] = rot(1, -10);
  const auto a = anglesOf(f);
  EXPECT_NEAR(a[static_cast<int>(C::LeftAnkleFlexion)], 10, 1e-9);
  // Internal foot rotation of the right foot: the toes turn medially (+Y), which also shows as toe-in progression.
  f = neutral();
  f.axes[S::RightFoot] = rot(2, 12);
  const auto b = anglesOf(f);
  EXPECT_NEAR(b[static_cast<int>(C::RightAnkleRotation)], 12, 1e-9);
  EXPECT_NEAR(b[static_cast<int>(C::RightFootProgression)], 12, 1e-9);
  EXPECT_NEAR(b[static_cast<int>(C::RightAnkleFlexion)], 0, 1e-9);
}

TEST(ClinicalAngles, PelvisIsTheRightSidePelvis) {
  SegmentFrames f = neutral();
  // Everything turns with the pelvis, so only the pelvis angles change.
  auto all = [&](const Eigen::Matrix3d& r) {
    for (int s = 0; s < S::kCount; ++s) f.axes[s] = r;
  };
  all(rot(1, 10));  // anterior tilt: the pelvis' X tips down
  auto a = anglesOf(f);
  EXPECT_NEAR(a[static_cast<int>(C::PelvisTilt)], 10, 1e-9);
  all(rot(0, -4));  // right side up: the left-pointing Y tips down
  a = anglesOf(f);
  EXPECT_NEAR(a[static_cast<int>(C::PelvisObliquity)], 4, 1e-9);
  EXPECT_NEAR(a[static_cast<int>(C::LeftHipAbduction)], 0, 1e-9);
  all(rot(2, 8));  // right side forward
  a = anglesOf(f);
  EXPECT_NEAR(a[static_cast<int>(C::PelvisRotation)], 8, 1e-9);
  EXPECT_NEAR(a[static_cast<int>(C::LeftFootProgression)], -8, 1e-9);  // the left foot now points outwards
}

TEST(ClinicalAngles, MissingSegmentsGiveNaNOnlyWhereTheyAreNeeded) {
  SegmentFrames f = neutral();
  f.valid &= ~(1u << S::LeftFoot);
  const auto a = anglesOf(f);
  EXPECT_TRUE(std::isnan(a[static_cast<int>(C::LeftAnkleFlexion)]));
  EXPECT_TRUE(std::isnan(a[static_cast<int>(C::LeftFootProgression)]));
  EXPECT_FALSE(std::isnan(a[static_cast<int>(C::LeftKneeFlexion)]));
  EXPECT_FALSE(std::isnan(a[static_cast<int>(C::RightAnkleFlexion)]));
}

TEST(ClinicalAngles, NamesAndJoints) {
  EXPECT_EQ(clinicalChannelName(0), "left_hip_flexion");
  EXPECT_EQ(clinicalChannelName(static_cast<int>(C::PelvisObliquity)), "pelvis_obliquity");
  EXPECT_EQ(clinicalChannelName(static_cast<int>(C::RightFootProgression)), "right_foot_progression");
  EXPECT_EQ(clinicalChannelFromName("right_knee_rotation"), static_cast<int>(C::RightKneeRotation));
  EXPECT_EQ(clinicalChannelFromName("knee"), -1);
  for (int c = 0; c < kClinicalChannelCount; ++c) {
    const int j = clinicalJointOf(c);
    EXPECT_GE(c, clinicalJointFirstChannel(j));
    EXPECT_LT(c, clinicalJointFirstChannel(j) + clinicalJointChannelCount(j));
    EXPECT_EQ(clinicalChannelName(c).substr(0, clinicalJointName(j).size()), clinicalJointName(j));
  }
}

TEST(ClinicalAngles, ProgressionFollowsThePelvisAndSnapsToAnAxis) {
  Eigen::MatrixX3d origin(3, 3), forward(0, 3);
  origin << 0.0, 0.0, 0.9, std::nan(""), std::nan(""), std::nan(""), -2.0, 0.3, 0.92;  // walking along -X
  const auto snapped = progressionFrame(origin, forward, Eigen::Vector3d::UnitZ(), true);
  ASSERT_TRUE(snapped);
  EXPECT_TRUE(snapped->col(0).isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(snapped->col(2).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(snapped->col(1).isApprox(-Eigen::Vector3d::UnitY()));
  const auto free = progressionFrame(origin, forward, Eigen::Vector3d::UnitZ(), false);
  ASSERT_TRUE(free);
  EXPECT_NEAR(free->col(0).y(), 0.3 / std::hypot(2.0, 0.3), 1e-12);
  // Standing still: the pelvis' own forward axis decides.
  Eigen::MatrixX3d still(2, 3), ahead(2, 3);
  still << 0, 0, 1, 0.01, 0, 1;
  ahead << 0, 1, 0.1, 0, 1, -0.1;
  const auto standing = progressionFrame(still, ahead, Eigen::Vector3d::UnitZ(), true);
  ASSERT_TRUE(standing);
  EXPECT_TRUE(standing->col(0).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_FALSE(progressionFrame(still, Eigen::MatrixX3d(0, 3), Eigen::Vector3d::UnitZ(), true));
}
}  // namespace ASPACE_TEST_FILE
