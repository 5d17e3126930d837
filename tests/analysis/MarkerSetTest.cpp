#include "aspace/analysis/MarkerSet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "aspace/analysis/MarkerSetCatalog.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;

TEST(MarkerSet, LabelNormalisation) {
  EXPECT_EQ(MarkerSet::normaliseLabel("Walker:L.ASIS "), "lasis");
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

TEST(MarkerSetCatalog, LiteralLabelsFirstThenLandmarks) {
  // sample28/type1.C3D has both RMALL (malleolus) and RANK: Plug-in Gait's RANK is taken literally.
  const std::vector<std::string> labels = {"LASI", "RASI", "SACR", "LKNE", "RKNE", "LMALL", "RMALL", "LANK", "RANK"};
  const MarkerSetChoice c = MarkerSetCatalog::choose(labels);
  ASSERT_NE(c.set, nullptr);
  EXPECT_EQ(c.set->name(), "plug-in-gait-lower");
  ASSERT_EQ(c.binding.alternatives(index(Joint::RightAnkle)).front().size(), 1u);
  EXPECT_EQ(c.binding.alternatives(index(Joint::RightAnkle)).front()[0].marker, 8);
  EXPECT_EQ(c.binding.synonymTerms(), 0);
  // Without RANK the malleolus marker is read by landmark, and counted as such.
  const MarkerSetChoice d = MarkerSetCatalog::choose({"LASI", "RASI", "SACR", "LKNE", "RKNE", "LMALL", "RMALL"});
  ASSERT_NE(d.set, nullptr);
  EXPECT_EQ(d.binding.alternatives(index(Joint::RightAnkle)).front()[0].marker, 6);
  EXPECT_EQ(d.binding.synonymTerms(), 2);
}

TEST(MarkerSetCatalog, EveryPresetScoredWinnerAndRunnerUp) {
  // Qualisys ISB names: the qualisys preset literally, Plug-in Gait only through synonyms.
  const std::vector<std::string> labels = {"L_IAS", "R_IAS", "L_IPS", "R_IPS", "L_FLE", "L_FME", "R_FLE", "R_FME",
                                           "L_FAL", "L_TAM", "R_FAL", "R_TAM", "L_FCC", "R_FCC"};
  const auto ranking = MarkerSetCatalog::rank(LabelIndex(labels));
  ASSERT_EQ(ranking.size(), MarkerSetCatalog::presets().size());
  EXPECT_EQ(ranking[0].set->name(), "qualisys");
  EXPECT_EQ(ranking[0].resolved, 7);
  EXPECT_EQ(ranking[0].binding.synonymTerms(), 0);
  EXPECT_TRUE(ranking[0].eligible);
  EXPECT_GT(ranking[1].binding.synonymTerms(), 0);
  EXPECT_EQ(ranking[1].resolved, 7);
  // Presets for skeletons are scored too, and say why they cannot be chosen.
  for (const auto& s : MarkerSetCatalog::rank(LabelIndex(labels), LabelKind::Markers))
    if (s.set->kind() == LabelKind::BoneEnds) EXPECT_NE(s.why_not.find("reads bone-ends"), std::string::npos);
}

TEST(MarkerSetCatalog, TwoLabelsForOneLandmarkAreReported) {
  // "L.Knee" and "L_FLE" both read as the left lateral knee; Plug-in Gait takes the first.
  const MarkerSetChoice c = MarkerSetCatalog::choose({"LASI", "RASI", "SACR", "L.Knee", "L_FLE", "RKNE", "LANK", "RANK"});
  ASSERT_NE(c.set, nullptr);
  ASSERT_FALSE(c.binding.notes().empty());
  EXPECT_NE(c.binding.notes()[0].find("'L.Knee' and 'L_FLE' both read as left lateral knee"), std::string::npos)
      << c.binding.notes()[0];
}
}  // namespace ASPACE_TEST_FILE
