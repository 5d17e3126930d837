#include "aspace/analysis/BodyModel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;

TEST(BodyModel, PostureLayoutNames) {
  EXPECT_EQ(BodyModel::postureSize(PostureVariant::FullBody), 37);
  EXPECT_EQ(BodyModel::postureSize(PostureVariant::LowerBody), 16);
  EXPECT_EQ(BodyModel::entryName(PostureVariant::FullBody, 0), "u");
  EXPECT_EQ(BodyModel::entryName(PostureVariant::FullBody, 1), "hip.elevation");
  EXPECT_EQ(BodyModel::entryName(PostureVariant::FullBody, 13), "left_thigh.elevation");
  EXPECT_EQ(BodyModel::entryName(PostureVariant::FullBody, 36), "right_forearm.longitude");
  EXPECT_EQ(BodyModel::entryName(PostureVariant::LowerBody, 15), "right_leg.longitude");
  EXPECT_EQ(BodyModel::entryName(PostureVariant::LowerBody, 16), "");
}

TEST(BodyModel, OneRuleReadsAVariantFromItsTagOrShortName) {
  EXPECT_EQ(BodyModel::variantFromName("full-body-37"), PostureVariant::FullBody);
  EXPECT_EQ(BodyModel::variantFromName("full"), PostureVariant::FullBody);
  EXPECT_EQ(BodyModel::variantFromName("lower-body-16"), PostureVariant::LowerBody);
  EXPECT_EQ(BodyModel::variantFromName("lower"), PostureVariant::LowerBody);
  EXPECT_EQ(BodyModel::variantTag(PostureVariant::LowerBody), "lower-body-16");
  // Names that merely contain a variant's name were accepted by one of the two old rules only.
  for (const char* other : {"", "Full", "lower-body", "full-body-37 ", "not-lower"})
    EXPECT_FALSE(BodyModel::variantFromName(other).has_value()) << other;
}

TEST(BodyModel, Eq2AnglesOfAxisSegments) {
  const double h = std::numbers::pi / 2;
  const Eigen::Vector3d o(1, 2, 3);
  Eigen::Vector3d a = BodyModel::absoluteAngles(o, o + Eigen::Vector3d(0, -0.4, 0));  // hanging down
  EXPECT_DOUBLE_EQ(a.x(), -h);
  EXPECT_DOUBLE_EQ(a.y(), 0.0);
  EXPECT_DOUBLE_EQ(a.z(), 0.0);
  a = BodyModel::absoluteAngles(o, o + Eigen::Vector3d(0.3, 0, 0.3));  // 45 deg in the floor plane
  EXPECT_DOUBLE_EQ(a.x(), 0.0);
  EXPECT_NEAR(a.y(), std::atan(1 / std::sqrt(1.0)), 1e-15);
  EXPECT_NEAR(a.z(), std::numbers::pi / 4, 1e-15);
  a = BodyModel::absoluteAngles(o, o);  // zero length: guarded, not NaN
  EXPECT_EQ(a, Eigen::Vector3d::Zero());
}

TEST(BodyModel, RelativeAnglesAndMissingJoint) {
  JointFrame j;
  j.position.setZero();
  j.valid = (1u << kJointCount) - 1;
  // Everything at the origin except: hips 0.2 apart along -x (left to right), left knee below
  // the left hip, thorax above the pelvis.
  j.position.col(index(Joint::LeftHip)) << 0.1, 0, 0;
  j.position.col(index(Joint::RightHip)) << -0.1, 0, 0;
  j.position.col(index(Joint::LeftKnee)) << 0.1, -0.4, 0.0;
  j.position.col(index(Joint::Thorax)) << 0, 0.5, 0;
  double x[37];
  ASSERT_TRUE(BodyModel::posture(j, 0.93, PostureVariant::FullBody, x));
  const double h = std::numbers::pi / 2;
  EXPECT_DOUBLE_EQ(x[0], 0.93);
  EXPECT_DOUBLE_EQ(x[1], 0.0);   // hip elevation (absolute)
  EXPECT_DOUBLE_EQ(x[2], -h);    // hip latitude: points along -x
  EXPECT_DOUBLE_EQ(x[3], 0.0);
  EXPECT_DOUBLE_EQ(x[4], h);     // torso elevation relative to hip (0)
  EXPECT_DOUBLE_EQ(x[5], h);     // torso latitude 0 minus hip latitude -pi/2
  EXPECT_DOUBLE_EQ(x[13], -h);   // left thigh elevation
  EXPECT_DOUBLE_EQ(x[14], h);    // left thigh latitude relative to hip
  j.valid &= ~(1u << index(Joint::LeftKnee));
  EXPECT_FALSE(BodyModel::posture(j, 0.93, PostureVariant::FullBody, x));
  for (double v : x) EXPECT_TRUE(std::isnan(v));
  // The lower-body variant does not need the arms.
  j.valid = BodyModel::requiredJoints(PostureVariant::LowerBody);
  double lower[16];
  EXPECT_TRUE(BodyModel::posture(j, 0.93, PostureVariant::LowerBody, lower));
  EXPECT_DOUBLE_EQ(lower[4], -h);  // left thigh elevation relative to hip elevation 0
}
}  // namespace ASPACE_TEST_FILE
