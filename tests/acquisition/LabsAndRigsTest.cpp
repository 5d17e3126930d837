// Other labs' and tools' recordings, made by relabelling real files of data/ (docs/body-model.md, "Rigs and protocols checked"
// says which rigs were checked on real files and which only this way): MotionBuilder-style ASF/AMC
// (Vicon Blade, BodyLanguage), Mixamo and 3ds Max Biped BVH rigs, Nexus subject prefixes and two
// subjects in one C3D, Motive and CAST marker names; the AMC frame-rate comment and --rate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "common/Relabel.h"
#include "aspace/acquisition/AmcReader.h"
#include "aspace/acquisition/AsfSkeleton.h"
#include "aspace/acquisition/BvhReader.h"
#include "aspace/acquisition/C3dWriter.h"
#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/acquisition/SubjectSplit.h"
#include "aspace/acquisition/TextParsing.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::acquisition;
using aspace::analysis::BodyModel;
using aspace::analysis::TrialAnalyser;
using ::testing::HasSubstr;

namespace {
const std::string kData = std::string(ASPACE_DATA_DIR) + "/";

analysis::TrialAnalysis analyse(const Recording& r) {
  TrialAnalyser::Options o;
  o.label_kind = r.labelKind();
  o.declared_up_axis = r.declared_up_axis;
  return TrialAnalyser(o).analyse(r.markers, r.timeOfRow(0), footStrikeTimes(r, true));
}

// Largest difference between two posture sequences over the entries they share by name.
double postureDifference(const analysis::PostureSequence& a, const analysis::PostureSequence& b, analysis::PostureVariant v) {
  EXPECT_EQ(a.frameCount(), b.frameCount());
  double worst = 0;
  const int n = BodyModel::postureSize(v);
  for (int f = 0; f < std::min(a.frameCount(), b.frameCount()); ++f) {
    EXPECT_EQ(a.valid[f], b.valid[f]) << "frame " << f;
    if (!a.valid[f]) continue;
    for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(a.values(f, i) - b.values(f, i)));
  }
  return worst;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("aspace_labs_" + name)).string();
}
}  // namespace

// Vicon Blade / BodyLanguage / MotionBuilder-style ASF: the CMU skeleton and motion with every bone
// renamed as MotionBuilder names the same segment, and a Blade-style rate comment.
TEST(LabsAndRigs, MotionBuilderStyleAsfAmcReadsAsTheCmuOriginal) {
  const auto names = aspace::testing::cmuToMotionBuilderBones();
  const std::string asf = readTextFile(kData + "amc/cmu/07.asf");
  const std::string amc = readTextFile(kData + "amc/cmu/07_06.amc");
  const Recording original = AmcReader::parse(amc, "07_06.amc", AsfSkeleton::parse(asf, "07.asf"));
  const std::string blade_amc = "# Frame Rate: 120.000 fps\n" + aspace::testing::renameTokens(amc, names);
  const Recording blade = AmcReader::parse(blade_amc, "blade.amc", AsfSkeleton::parse(aspace::testing::renameTokens(asf, names), "blade.asf"));
  EXPECT_EQ(blade.rate(), 120.0);
  EXPECT_FALSE(blade.rate_assumed);
  EXPECT_TRUE(original.rate_assumed);

  const auto a = analyse(original), b = analyse(blade);
  ASSERT_NE(b.marker_set.set, nullptr);
  EXPECT_EQ(a.marker_set.set->name(), "cmu-asf");
  EXPECT_EQ(b.marker_set.set->name(), "mobu-asf");
  EXPECT_EQ(b.marker_set.resolved, 15);
  ASSERT_TRUE(b.variant.has_value());
  EXPECT_EQ(*b.variant, analysis::PostureVariant::FullBody);
  // The same joints, so the same postures, bit for bit.
  EXPECT_EQ(postureDifference(a.postures, b.postures, analysis::PostureVariant::FullBody), 0.0);
  EXPECT_EQ(a.strides.size(), b.strides.size());
  // The names mean bone ends here: the BVH map of the same names (joint origins) is not eligible.
  for (const auto& s : b.marker_set_ranking)
    if (s.set->name() == "mobu-bvh") EXPECT_FALSE(s.eligible) << s.why_not;
}

TEST(LabsAndRigs, AmcRateFromTheHeaderCommentOrGivenOtherwiseAssumedWithAWarning) {
  const std::string asf = readTextFile(kData + "amc/cmu/07.asf");
  const std::string amc = readTextFile(kData + "amc/cmu/07_06.amc");
  const auto skeleton = AsfSkeleton::parse(asf, "07.asf");
  EXPECT_EQ(AmcReader::parse("# Frame Rate: 200.000 fps\n" + amc, "x.amc", skeleton).rate(), 200.0);
  EXPECT_EQ(AmcReader::parse("#FrameRate 60\n" + amc, "x.amc", skeleton).rate(), 60.0);
  const Recording cmu = readRecording(kData + "amc/cmu/07_06.amc");
  EXPECT_EQ(cmu.rate(), 120.0);
  EXPECT_TRUE(cmu.rate_assumed);
  ASSERT_FALSE(cmu.warnings.empty());
  EXPECT_THAT(cmu.warnings.back(), HasSubstr("120 Hz assumed"));
  EXPECT_THAT(cmu.warnings.back(), HasSubstr("--rate"));
  ReadOptions o;
  o.rate_hz = 120.0;
  const Recording given = readRecording(kData + "amc/cmu/07_06.amc", o);
  EXPECT_FALSE(given.rate_assumed);
  for (const auto& w : given.warnings) EXPECT_THAT(w, ::testing::Not(HasSubstr("assumed")));
  // A rate that overrides one the file states is said.
  o.rate_hz = 50.0;
  const Recording c3d = readRecording(kData + "c3d/btk/Gait.c3d", o);
  EXPECT_EQ(c3d.rate(), 50.0);
  EXPECT_THAT(c3d.warnings.back(), HasSubstr("overrides the file's 100 Hz"));
}

// Mixamo (mixamorig:Hips, LeftUpLeg, LeftArm = shoulder) and 3ds Max Biped (Bip01_L_Thigh) rigs:
// 131_01.bvh's joints renamed; the lower body reads the same joints as the original.
TEST(LabsAndRigs, MixamoAndBipedBvhRigsResolveTheBody) {
  const std::string bvh = readTextFile(kData + "bvh/cmu/131_01.bvh");
  const Recording original = BvhReader::parse(bvh, "131_01.bvh");
  const auto a = analyse(original);
  ASSERT_EQ(a.marker_set.set->name(), "cmu-bvh");
  struct Rig {
    std::map<std::string, std::string> names;
    const char* set;
  };
  for (const Rig& rig : {Rig{aspace::testing::biovisionToMixamoJoints("mixamorig:"), "mobu-bvh"},
                         Rig{aspace::testing::biovisionToMixamoJoints(""), "mobu-bvh"},
                         Rig{aspace::testing::biovisionToBipedJoints(), "biped-bvh"}}) {
    SCOPED_TRACE(rig.set);
    const Recording r = BvhReader::parse(aspace::testing::renameTokens(bvh, rig.names), "rig.bvh");
    const auto b = analyse(r);
    ASSERT_NE(b.marker_set.set, nullptr);
    EXPECT_EQ(b.marker_set.set->name(), rig.set);
    EXPECT_EQ(b.marker_set.resolved, 15);
    ASSERT_TRUE(b.variant.has_value());
    // Pelvis, hips, knees, ankles are the same joint origins: the lower-body entries agree.
    for (int f = 0; f < a.postures.frameCount(); ++f) {
      if (!a.postures.valid[f]) continue;
      for (const char* entry : {"u", "hip.elevation", "left_thigh.elevation", "right_leg.latitude", "left_leg.longitude"}) {
        int i = 0;
        while (BodyModel::entryName(analysis::PostureVariant::FullBody, i) != entry) ++i;
        ASSERT_NEAR(a.postures.values(f, i), b.postures.values(f, i), 1e-12) << entry << " frame " << f;
      }
    }
  }
}

// A Vicon Nexus trial of a labelled subject: every label "Walker:LASI", the lab Y up; and two
// subjects in one file, split into one recording each.
TEST(LabsAndRigs, NexusSubjectPrefixesAndTwoSubjectsInOneC3d) {
  Recording pig = readRecording(kData + "c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
  const auto before = analyse(pig);
  // z up -> y up: (x, y, z) -> (x, z, -y).
  Recording nexus = aspace::testing::relabelled(pig, [](const std::string& l) { return "Walker:" + l; });
  nexus.subject = "Walker";  // Nexus names the subject in SUBJECTS:NAMES as in the prefix
  for (int f = 0; f < nexus.frameCount(); ++f)
    for (int m = 0; m < nexus.markers.markerCount(); ++m)
      if (!nexus.markers.isMissing(f, m)) {
        const Eigen::Vector3d p = nexus.markers.position(f, m);
        nexus.markers.setPosition(f, m, Eigen::Vector3d(p.x(), p.z(), -p.y()));
      }
  const std::string path = tempPath("nexus.c3d");
  C3dWriter::write(nexus, path);
  const Recording back = readRecording(path);
  EXPECT_EQ(back.markers.labels[0].rfind("Walker:", 0), 0u);
  const auto after = analyse(back);
  ASSERT_NE(after.marker_set.set, nullptr);
  EXPECT_EQ(after.marker_set.set->name(), "plug-in-gait");
  EXPECT_EQ(after.marker_set.resolved, 15);
  EXPECT_EQ(after.up_axis.letter(), 'y');
  EXPECT_EQ(after.strides.size(), before.strides.size());
  EXPECT_EQ(splitSubjects(back).size(), 1u);
  EXPECT_EQ(splitSubjects(back).front().subject, "Walker");

  // Two subjects: the same walk as "A:..." and, 2 m aside, "B:...".
  const Recording two = aspace::testing::twoSubjects(pig);
  const int n = pig.markers.markerCount();
  const std::string both = tempPath("two.c3d");
  C3dWriter::write(two, both);
  const auto parts = readSubjects(both);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].subject, "A");
  EXPECT_EQ(parts[1].subject, "B");
  for (const auto& p : parts) {
    EXPECT_EQ(p.markers.markerCount(), n);
    const auto a = analyse(p);
    ASSERT_NE(a.marker_set.set, nullptr);
    EXPECT_EQ(a.marker_set.set->name(), "plug-in-gait");
    EXPECT_EQ(a.marker_set.resolved, 15);
    EXPECT_EQ(a.strides.size(), before.strides.size());
  }
  ReadOptions only;
  only.subject = "B";
  EXPECT_EQ(readSubjects(both, only).size(), 1u);
  only.subject = "C";
  try {
    readSubjects(both, only);
    ADD_FAILURE() << "no error for an unknown subject";
  } catch (const ReadError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no subject 'C' in the file (subjects: A, B)"));
  }
  std::filesystem::remove(path);
  std::filesystem::remove(both);
}

// OptiTrack Motive baseline names (streamed as Asset:Label) and CAST names with other separators
// and case, on the markers of a real Plug-in Gait trial.
TEST(LabsAndRigs, MotiveAndCastNamesOfARealTrial) {
  const Recording pig = readRecording(kData + "c3d/c3d.org/sample32/vicon_zerowire.c3d");
  const auto before = analyse(pig);
  const std::map<std::string, std::string> motive = {
      {"LASI", "WaistLFront"}, {"RASI", "WaistRFront"}, {"LPSI", "WaistLBack"}, {"RPSI", "WaistRBack"},
      {"LKNE", "LKneeOut"},    {"RKNE", "RKneeOut"},    {"LANK", "LAnkleOut"},  {"RANK", "RAnkleOut"},
      {"LHEE", "LHeel"},       {"RHEE", "RHeel"},       {"C7", "BackTop"},      {"CLAV", "Chest"},
      {"LSHO", "LShoulderTop"}, {"RSHO", "RShoulderTop"}, {"LELB", "LElbowOut"}, {"RELB", "RElbowOut"},
      {"LWRA", "LWristOut"},   {"LWRB", "LWristIn"},    {"RWRA", "RWristOut"},  {"RWRB", "RWristIn"},
      {"LFHD", "HeadFront"},   {"RFHD", "HeadSide"},    {"LBHD", "HeadTop"},    {"RBHD", "HeadBack"}};
  const Recording m = aspace::testing::relabelled(pig, [&](const std::string& l) {
    const auto it = motive.find(l);
    return "Skeleton:" + (it == motive.end() ? l : it->second);
  });
  const auto a = analyse(m);
  ASSERT_NE(a.marker_set.set, nullptr);
  EXPECT_EQ(a.marker_set.set->name(), "motive");
  EXPECT_EQ(a.marker_set.resolved, 15);
  EXPECT_EQ(a.strides.size(), before.strides.size());

  const std::map<std::string, std::string> cast = {{"LASI", "l_asis"}, {"RASI", "R ASIS"}, {"LPSI", "L.PSIS"},
                                                   {"RPSI", "r-psis"}, {"LKNE", "LLE"},    {"RKNE", "RLE"},
                                                   {"LANK", "LLM"},    {"RANK", "rlm"},    {"LHEE", "LCA"},
                                                   {"RHEE", "RCA"}};
  const Recording c = aspace::testing::relabelled(pig, [&](const std::string& l) {
    const auto it = cast.find(l);
    return it == cast.end() ? "x" + l : it->second;  // the rest unrecognisable
  });
  const auto b = analyse(c);
  ASSERT_NE(b.marker_set.set, nullptr);
  EXPECT_EQ(b.marker_set.resolved, 7);
  ASSERT_TRUE(b.variant.has_value());
  EXPECT_EQ(*b.variant, analysis::PostureVariant::LowerBody);
  EXPECT_EQ(b.strides.size(), before.strides.size());
  // Same markers, read by landmark: the lower-body postures agree with the original's.
  for (int f = 0; f < before.postures.frameCount(); ++f)
    if (before.postures.valid[f] && b.postures.valid[f])
      for (const char* entry : {"hip.elevation", "left_thigh.elevation", "right_leg.latitude"}) {
        int i = 0, k = 0;
        while (BodyModel::entryName(analysis::PostureVariant::FullBody, i) != entry) ++i;
        while (BodyModel::entryName(analysis::PostureVariant::LowerBody, k) != entry) ++k;
        ASSERT_NEAR(before.postures.values(f, i), b.postures.values(f, k), 1e-9) << entry;
      }
}
}  // namespace ASPACE_TEST_FILE
