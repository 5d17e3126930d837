// LabelNormaliser: subject prefixes, sides and the synonyms of the marker protocols it knows.
#include "aspace/analysis/LabelNormaliser.h"

#include <gtest/gtest.h>

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::analysis::LabelNormaliser;

TEST(LabelNormaliser, SubjectPrefixSideAndBody) {
  const auto p = LabelNormaliser::parse("Walker One:L.ASIS ");
  EXPECT_EQ(p.subject, "Walker One");
  EXPECT_EQ(p.name, "L.ASIS");
  EXPECT_EQ(p.side, 'L');
  EXPECT_EQ(p.body, "asis");
  EXPECT_EQ(p.landmark, "ASI");
  EXPECT_EQ(p.key(), "L:ASI");
  EXPECT_EQ(LabelNormaliser::parse("mixamorig:LeftUpLeg").subject, "mixamorig");
  EXPECT_EQ(LabelNormaliser::literal("Subj:R.Knee"), "rknee");
  EXPECT_EQ(LabelNormaliser::subject("NoPrefix"), "");
}

TEST(LabelNormaliser, OneLandmarkWhateverTheProtocol) {
  // Each row: spellings of one landmark in Plug-in Gait, Cortex/Helen Hayes, CAST, Qualisys/ISB,
  // Xsens MVN, Motive, Vicon Blade, OpenSim, BTS; with prefixes, separators and case.
  const std::vector<std::vector<std::string>> same = {
      {"LASI", "L.ASIS", "L_ASI", "l asi", "L_IAS", "pLeftASI", "Name:LASI", "WaistLFront", "LFWT", "l_asis", "LASIS",
       "Left ASIS"},
      {"RPSI", "R.PSIS", "R_IPS", "WaistRBack", "RBWT", "r psis"},
      {"SACR", "V.Sacral", "sacrum", "pSacrum", "S2", "VSAC"},
      {"LKNE", "L.Knee", "L_FLE", "pLeftKneeLatEpicondyle", "LKneeOut", "LLFC", "l knee", "L.Knee.Lat", "LLE"},
      {"RKNM", "RKNEin", "R_FME", "RMFC", "R.Knee.Medial", "pRightKneeMedEpicondyle", "R.Knee.Med", "RME"},
      {"LANK", "L.Ankle", "L_FAL", "LLMAL", "l mall", "pLeftLatMalleolus", "LAnkleOut", "LLM"},
      {"RANM", "RANKin", "R_TAM", "RMMAL", "RMED", "R.Ankle.Medial", "pRightMedMalleolus"},
      {"LHEE", "L.Heel", "L_FCC", "LCAL", "pLeftHeelFoot", "LHeel", "LCA"},
      {"C7", "CV7", "pC7SpinalProcess", "BackTop"},
      {"CLAV", "IJ", "SNJ", "pIJ"},
      {"RSHO", "R.Shoulder", "R_SAJ", "R.Acromium", "pRightAcromion", "r should", "RShoulderTop"},
      {"LELB", "L.Elbow", "L_HLE", "pLeftArmLatEpicondyle", "LElbowOut"},
      {"RWRA", "R_RSP", "pRightRadialStyloid", "RWristOut"},
      {"LWRB", "L_UHE", "pLeftUlnarStyloid", "LWristIn"},
      {"THEA", "Top.Head", "pTopOfHead", "HeadTop"},
      {"LFHD", "L_HDF"},
      {"RHEA", "Rear.Head", "HeadBack"},
  };
  for (const auto& group : same)
    for (const auto& label : group) EXPECT_EQ(LabelNormaliser::canonical(label), LabelNormaliser::canonical(group[0])) << label;
  // Different landmarks stay apart; the side is part of the key.
  EXPECT_NE(LabelNormaliser::canonical("LKNE"), LabelNormaliser::canonical("LKNEin"));
  EXPECT_NE(LabelNormaliser::canonical("LKNE"), LabelNormaliser::canonical("RKNE"));
  EXPECT_NE(LabelNormaliser::canonical("LKNE"), LabelNormaliser::canonical("LKJC"));
  EXPECT_NE(LabelNormaliser::canonical("LASI"), LabelNormaliser::canonical("LPSI"));
}

TEST(LabelNormaliser, AFirstLetterIsASideOnlyWhenTheRestIsALandmark) {
  for (const char* label : {"lowerback", "root", "RHEA", "LeftUpLeg", "lfemur", "rhumerus", "Marker_1", "*12"}) {
    const auto p = LabelNormaliser::parse(label);
    if (std::string(label) == "LeftUpLeg") {
      EXPECT_EQ(p.side, 'L');  // "Left" is a word of its own
      EXPECT_EQ(p.body, "upleg");
    } else {
      EXPECT_EQ(p.side, 0) << label;
    }
  }
  EXPECT_EQ(LabelNormaliser::parse("RHipAngles").landmark, "");  // a model output, not a hip marker
  EXPECT_EQ(LabelNormaliser::parse("Bip01 L Thigh").key(), LabelNormaliser::parse("Bip001_L_Thigh").key());
}

TEST(LabelNormaliser, SubjectsInOrderOfFirstAppearance) {
  EXPECT_EQ(LabelNormaliser::subjects({"A:LASI", "B:LASI", "A:RASI", "*1"}), (std::vector<std::string>{"A", "B"}));
}
}  // namespace ASPACE_TEST_FILE
