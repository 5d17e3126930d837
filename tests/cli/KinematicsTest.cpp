// Clinical angles on the real recordings: Plug-in Gait against the angles Vicon's own Plug-in Gait
// stored in the same files (same frames), the skeleton rule on CMU ASF/AMC and BVH, what a file
// without the markers says, and `aspace kinematics` as a child process (CSV, messages, the
// validation table committed in docs/kinematics.md).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>

#include "CliFixtures.h"
#include "ClinicalRecording.h"
#include "aspace/acquisition/RecordingReader.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using aspace::testing::runAspace;
using aspace::testing::slurp;

namespace {

std::string data(const std::string& rel) { return std::string(ASPACE_DATA_DIR) + "/" + rel; }

struct Checked {
  acquisition::Recording recording;
  cli::ClinicalRecording clinical;
  std::vector<cli::StoredAgreement> stored;
};

Checked check(const std::string& rel) {
  Checked c;
  c.recording = acquisition::readRecording(data(rel));
  c.clinical = cli::clinicalAngles(c.recording);
  c.stored = cli::compareWithStored(c.recording, c.clinical);
  return c;
}

const cli::StoredAgreement* channel(const Checked& c, analysis::ClinicalChannel ch) {
  for (const auto& a : c.stored)
    if (a.channel == static_cast<int>(ch)) return &a;
  return nullptr;
}

// The files with Vicon Plug-in Gait angles stored as points, as data/splits.json declares them
// ("kinematics": "validated"; data/SOURCES.md says where they come from).
const std::vector<std::string>& validationFiles() {
  static const std::vector<std::string> files = [] {
    const auto j = nlohmann::json::parse(slurp(std::string(ASPACE_DATA_DIR) + "/splits.json"));
    return j.at("kinematics").at("validated").get<std::vector<std::string>>();
  }();
  return files;
}

}  // namespace

// Vicon Workstation 5.2.9 output with every subject measurement in the file: reproduced exactly.
TEST(Kinematics, FunctionalWalkReproducesViconsPlugInGait) {
  const Checked c = check("c3d/btk/FunctionalWalk.c3d");
  EXPECT_EQ(c.clinical.model, "plug-in-gait");
  ASSERT_EQ(c.stored.size(), static_cast<size_t>(analysis::kClinicalChannelCount));
  for (const auto& a : c.stored) {
    SCOPED_TRACE(std::string(analysis::clinicalChannelName(a.channel)));
    EXPECT_GT(a.frames, 300);
    EXPECT_LT(a.rms, 0.02);
  }
  EXPECT_GT(channel(c, analysis::ClinicalChannel::LeftKneeFlexion)->correlation, 0.9999);
}

// Nexus 1.4 output: the file does not state its marker diameter (14 mm assumed); within 0.6°.
TEST(Kinematics, PigMotionFlatFootWithinAFractionOfADegree) {
  const Checked c = check("c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
  ASSERT_EQ(c.stored.size(), static_cast<size_t>(analysis::kClinicalChannelCount));
  for (const auto& a : c.stored) {
    SCOPED_TRACE(std::string(analysis::clinicalChannelName(a.channel)));
    EXPECT_LT(a.rms, 0.6);
  }
  bool noted = false;
  for (const auto& n : c.clinical.notes) noted = noted || n.find("marker diameter 14 mm (default") != std::string::npos;
  EXPECT_TRUE(noted);
}

// No PROCESSING group: hip and knee sagittal angles still within the target; the ankle is offset by
// the static plantarflexion the file cannot give, and the notes say so.
TEST(Kinematics, WithoutSubjectMeasurementsTheEstimatesAreNamed) {
  const Checked c = check("c3d/c3d.org/sample23/Vicon_analysis.c3d");
  using C = analysis::ClinicalChannel;
  for (C ch : {C::LeftHipFlexion, C::RightHipFlexion, C::LeftKneeFlexion, C::RightKneeFlexion}) {
    const auto* a = channel(c, ch);
    ASSERT_NE(a, nullptr);
    EXPECT_LT(a->rms, 3.0) << analysis::clinicalChannelName(static_cast<int>(ch));
    EXPECT_GT(a->correlation, 0.99);
  }
  EXPECT_GT(channel(c, C::LeftAnkleFlexion)->rms, 3.0);  // missing static offset: honest failure
  EXPECT_GT(channel(c, C::LeftAnkleFlexion)->correlation, 0.99);
  std::string notes;
  for (const auto& n : c.clinical.notes) notes += n + "\n";
  EXPECT_NE(notes.find("leg length"), std::string::npos) << notes;
  EXPECT_NE(notes.find("estimated from the markers"), std::string::npos) << notes;
  EXPECT_NE(notes.find("knee width 100 mm (default"), std::string::npos) << notes;
  EXPECT_NE(notes.find("no static calibration offsets"), std::string::npos) << notes;
}

TEST(Kinematics, FileWithoutMarkersSaysWhichAreMissing) {
  const Checked c = check("c3d/btk/parameterOverflow.c3d");  // Vicon angles, but no marker has a sample
  EXPECT_EQ(c.clinical.model, "");
  for (const auto& u : c.clinical.unavailable) EXPECT_NE(u.find("missing LASI, RASI"), std::string::npos) << u;
  for (int ch = 0; ch < analysis::kClinicalChannelCount; ++ch) EXPECT_FALSE(c.clinical.angles.col(ch).array().isFinite().any());
}

TEST(Kinematics, SkeletonAnglesFromCmuAmc) {
  const Checked c = check("amc/cmu/07_01.amc");
  EXPECT_EQ(c.clinical.model, "skeleton (cmu-asf)");
  using C = analysis::ClinicalChannel;
  const auto range = [&](C ch) {
    const auto col = c.clinical.angles.col(static_cast<int>(ch));
    EXPECT_TRUE(col.allFinite());
    return col.maxCoeff() - col.minCoeff();
  };
  // Walking: knee flexion spans about 60°, hip flexion 40-70°, ankle about 30°.
  for (C ch : {C::LeftKneeFlexion, C::RightKneeFlexion}) {
    EXPECT_GT(range(ch), 45);
    EXPECT_LT(range(ch), 80);
  }
  // Subject 7 takes long steps: the AMC's own femur flexion dof spans 70° in this trial.
  for (C ch : {C::LeftHipFlexion, C::RightHipFlexion}) {
    EXPECT_GT(range(ch), 30);
    EXPECT_LT(range(ch), 75);
  }
  for (C ch : {C::LeftAnkleFlexion, C::RightAnkleFlexion}) {
    EXPECT_GT(range(ch), 15);
    EXPECT_LT(range(ch), 50);
  }
  // Knee hyperextension stays small and the knee flexes to 50-75° in swing.
  EXPECT_GT(c.clinical.angles.col(static_cast<int>(C::LeftKneeFlexion)).minCoeff(), -10);
  EXPECT_GT(c.clinical.angles.col(static_cast<int>(C::LeftKneeFlexion)).maxCoeff(), 50);
  EXPECT_TRUE(c.stored.empty());
}

TEST(Kinematics, SkeletonAnglesFromCmuBvh) {
  const Checked c = check("bvh/cmu/131_01.bvh");
  EXPECT_EQ(c.clinical.model, "skeleton (cmu-bvh)");
  const auto knee = c.clinical.angles.col(static_cast<int>(analysis::ClinicalChannel::RightKneeFlexion));
  EXPECT_TRUE(knee.allFinite());
  EXPECT_GT(knee.maxCoeff() - knee.minCoeff(), 30);
}

TEST(KinematicsCommand, CsvHasOneRowPerFrameAndEmptyColumnsWhereMarkersAreMissing) {
  const std::string out = std::filesystem::temp_directory_path() / "aspace_kinematics.csv";
  const auto r = runAspace("kinematics " + data("c3d/c3d.org/sample23/Vicon_analysis.c3d") + " --csv " + out, "kin_csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = slurp(out);
  std::istringstream lines(csv);
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  EXPECT_EQ(header.rfind("time_s,left_hip_flexion_deg,left_hip_abduction_deg,left_hip_rotation_deg,left_knee_flexion_deg", 0), 0u)
      << header;
  EXPECT_NE(header.find(",pelvis_tilt_deg,pelvis_obliquity_deg,pelvis_rotation_deg,"), std::string::npos);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), analysis::kClinicalChannelCount);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 694 + 1);  // 694 frames
  EXPECT_EQ(first.rfind("0.000000,", 0), 0u) << first;  // frame 1 at t = 0

  // Cluster markers only (no ASIS): every column empty, and stderr names the missing markers.
  const auto e = runAspace("kinematics " + data("c3d/c3d.org/sample01/Eb015pi.c3d") + " --csv " + out, "kin_missing");
  ASSERT_EQ(e.status, 0) << e.err;
  EXPECT_NE(e.err.find("left_knee: not available: no pelvis: missing LASI, RASI, SACR or LPSI+RPSI"), std::string::npos) << e.err;
  std::istringstream empty(slurp(out));
  std::getline(empty, header);
  std::getline(empty, first);
  EXPECT_EQ(first.find_first_not_of(",", first.find(',')), std::string::npos) << first;
}

TEST(KinematicsCommand, UnreadableFileIsAnErrorAndTheOthersAreStillWritten) {
  const std::string out = std::filesystem::temp_directory_path() / "aspace_kinematics_two.csv";
  const auto r = runAspace("kinematics " + data("c3d/btk/Empty.c3d") + " " + data("c3d/c3d.org/sample03/gait-pig.c3d") +
                               " --csv " + out,
                           "kin_bad");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("error: " + data("c3d/btk/Empty.c3d") + ":"), std::string::npos) << r.err;
  const std::string csv = slurp(out);
  EXPECT_EQ(csv.rfind("file,time_s,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 142 + 1);
}

// docs/kinematics.md carries the table `aspace kinematics --markdown` prints for the validation
// files; its figures must be the ones measured now (to the 0.01° they are printed with).
TEST(KinematicsCommand, ValidationTableInTheDocsIsTheMeasuredOne) {
  ASSERT_EQ(validationFiles().size(), 7u);
  std::string files;
  for (const auto& f : validationFiles()) files += " " + data(f);
  const auto r = runAspace("kinematics --markdown" + files, "kin_markdown");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string doc = slurp(std::string(ASPACE_SOURCE_DIR) + "/docs/kinematics.md");
  const auto begin = doc.find("<!-- validation table -->"), end = doc.find("<!-- end of validation table -->");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  std::string committed = doc.substr(begin, end - begin);
  committed = committed.substr(committed.find('\n') + 1);
  std::istringstream measured(r.out), inDoc(committed);
  std::string a, b;
  int rows = 0;
  const std::regex number(R"(-?\d+\.\d+)");
  while (std::getline(measured, a)) {
    ASSERT_TRUE(std::getline(inDoc, b)) << "docs table ends before: " << a;
    // Same text apart from the numbers, and numbers within one printed unit.
    EXPECT_EQ(std::regex_replace(a, number, "#"), std::regex_replace(b, number, "#")) << a << "\n" << b;
    std::vector<double> na, nb;
    for (std::sregex_iterator i(a.begin(), a.end(), number), e; i != e; ++i) na.push_back(std::stod(i->str()));
    for (std::sregex_iterator i(b.begin(), b.end(), number), e; i != e; ++i) nb.push_back(std::stod(i->str()));
    ASSERT_EQ(na.size(), nb.size()) << a;
    for (size_t k = 0; k < na.size(); ++k) EXPECT_NEAR(na[k], nb[k], 0.0101) << a << "\n" << b;
    ++rows;
  }
  EXPECT_GT(rows, 40);
}
}  // namespace ASPACE_TEST_FILE
