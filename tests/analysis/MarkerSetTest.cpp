#include "aspace/analysis/MarkerSet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "aspace/analysis/MarkerSetCatalog.h"

using namespace aspace::analysis;

TEST(MarkerSet, LabelNormalisation) {
  EXPECT_EQ(MarkerSet::normaliseLabel("A22:LASI"), "lasi");
  EXPECT_EQ(MarkerSet::normaliseLabel("R.Knee.Medial"), "rkneemedial");
  EXPECT_EQ(MarkerSet::normaliseLabel("r asis"), "rasis");
  EXPECT_EQ(MarkerSet::normaliseLabel("L_IAS"), "lias");
}

TEST(MarkerSet, WeightedMeanAndAlternativesPerFrame) {
  MarkerSet s("test");
  s.define(Joint::Pelvis, {{"A", 3.0}, {"B", 1.0}});
  s.mean(Joint::Pelvis, {"C"});
  MarkerSetBinding b = s.bind({"subj:a", "B", "c"});
  ASSERT_TRUE(b.resolves(Joint::Pelvis));
  EXPECT_EQ(b.resolvedJointCount(), 1);
  EXPECT_EQ(b.missingJoints().size(), 14u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double frame[9] = {4, 0, 0, 0, 4, 0, 9, 9, 9};
  JointFrame j;
  b.computeJoints(frame, j);
  ASSERT_TRUE(j.isValid(Joint::Pelvis));
  EXPECT_EQ(j.at(Joint::Pelvis), Eigen::Vector3d(3, 1, 0));  // (3*A + B) / 4
  frame[4] = nan;  // B missing: the second definition is used
  b.computeJoints(frame, j);
  EXPECT_EQ(j.at(Joint::Pelvis), Eigen::Vector3d(9, 9, 9));
  frame[6] = nan;  // C missing too: invalid, NaN
  b.computeJoints(frame, j);
  EXPECT_FALSE(j.isValid(Joint::Pelvis));
  EXPECT_TRUE(std::isnan(j.position(0, 0)));
}

TEST(MarkerSetCatalog, ChoosesByCoverage) {
  // Plug-in Gait lower body: the lower preset wins the tie with the full-body one.
  std::vector<std::string> pig_lower = {"LASI", "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB", "LANK",
                                        "LHEE", "LTOE", "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE"};
  MarkerSetChoice c = MarkerSetCatalog::choose(pig_lower);
  ASSERT_NE(c.set, nullptr);
  EXPECT_EQ(c.set->name(), "plug-in-gait-lower");
  EXPECT_EQ(c.resolved, 7);
  EXPECT_TRUE(c.binding.coversLowerBody());
  EXPECT_FALSE(c.binding.coversFullBody());
  EXPECT_EQ(MarkerSetCatalog::choose({"nothing", "here"}).set, nullptr);
  EXPECT_NE(MarkerSetCatalog::find("cmu-asf"), nullptr);
  EXPECT_EQ(MarkerSetCatalog::find("no-such-set"), nullptr);
}
