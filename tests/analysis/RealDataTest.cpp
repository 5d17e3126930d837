// Golden tests of the body model on the real recordings in data/ (readers from acquisition).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/PostureExtractor.h"
#include "aspace/analysis/Resampler.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::analysis;

namespace {
acquisition::Recording readData(const std::string& rel) {
  const std::string p = std::string(ASPACE_DATA_DIR) + "/" + rel;
  return acquisition::readRecording(p);
}

TrialAnalysis analyse(const acquisition::Recording& r) {
  return TrialAnalyser().analyse(r.markers, r.timeOfRow(0), acquisition::footStrikeTimes(r, true));
}

// Rotates a lab-frame sequence about the lab's vertical axis and shifts it horizontally.
MarkerSequence turned(MarkerSequence m, const UpAxis& up, double angle, const Eigen::Vector3d& shift_internal) {
  const Eigen::Matrix3d to = up.toInternal();
  const Eigen::Matrix3d r = to.transpose() * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix() * to;
  const Eigen::Vector3d shift = to.transpose() * shift_internal;
  for (int f = 0; f < m.frameCount(); ++f)
    for (int k = 0; k < m.markerCount(); ++k)
      if (!m.isMissing(f, k)) m.setPosition(f, k, r * m.position(f, k) + shift);
  return m;
}
}  // namespace

// The walking files of data/SOURCES.md: the preset auto-picked, joints resolved, up axis, variant.
TEST(RealData, MarkerSetAutoPickPerWalkingFile) {
  struct Expect {
    const char* file;
    const char* set;
    int resolved;
    char up;
    const char* variant;
  };
  const Expect expected[] = {
      {"c3d/c3d.org/sample00_MotionAnalysisCorporation/Walk1.c3d", "helen-hayes", 15, 'z', "full"},
      {"c3d/c3d.org/sample11/evart.c3d", "helen-hayes", 14, 'z', "lower"},
      {"c3d/c3d.org/sample06/newwalk.c3d", "helen-hayes", 14, 'z', "lower"},
      {"c3d/c3d.org/sample32/vicon_zerowire.c3d", "plug-in-gait", 15, 'z', "full"},
      {"c3d/c3d.org/sample34/AlbertoINT.c3d", "xsens", 15, 'z', "full"},
      {"c3d/ezc3d/Qualisys.c3d", "qualisys", 15, 'z', "full"},
      {"c3d/btk/PiG_Motion-FlatFoot-Full.c3d", "plug-in-gait", 15, 'z', "full"},
      {"c3d/btk/Gait.c3d", "helen-hayes", 14, 'z', "lower"},
      {"trc/btk/Gait.trc", "helen-hayes", 14, 'z', "lower"},
      {"trc/opensim/subject01_walk1.trc", "opensim-gait2354", 15, 'y', "full"},
      {"trc/opensim/motion_capture_walk.trc", "opensim-fullbody", 14, 'y', "lower"},
      {"amc/cmu/02_01.amc", "cmu-asf", 15, 'y', "full"},
      {"amc/cmu/07_06.amc", "cmu-asf", 15, 'y', "full"},
      {"amc/cmu/35_03.amc", "cmu-asf", 15, 'y', "full"},
      {"bvh/cmu/131_01.bvh", "cmu-bvh", 15, 'y', "full"},
      {"c3d/c3d.org/sample03/gait-pig.c3d", "plug-in-gait-lower", 7, 'z', "lower"},
      {"c3d/c3d.org/sample23/Vicon_analysis.c3d", "plug-in-gait", 10, 'z', "lower"},
      {"c3d/c3d.org/sample26/Capture0002.c3d", "descriptive", 10, 'z', "lower"},
      {"c3d/c3d.org/sample28/dynamic.C3D", "descriptive", 7, 'y', "lower"},
      {"c3d/btk/561xxa01_anonym.C3D", "descriptive", 10, 'y', "lower"},
      {"c3d/btk/FunctionalWalk.c3d", "plug-in-gait-lower", 7, 'z', "lower"},  // upper-body markers never valid
      {"c3d/opensim/walking2.c3d", "opensim-joint-centres", 9, 'z', "lower"},
      {"c3d/c3d.org/sample00_Vicon/pyCGM2_lower_limb_CGM24_Walking01.c3d", "plug-in-gait-lower", 7, 'z', "lower"},
  };
  for (const auto& e : expected) {
    SCOPED_TRACE(e.file);
    const auto r = readData(e.file);
    const TrialAnalysis a = analyse(r);
    ASSERT_NE(a.marker_set.set, nullptr);
    EXPECT_EQ(a.marker_set.set->name(), e.set);
    EXPECT_EQ(a.marker_set.resolved, e.resolved);
    EXPECT_TRUE(a.up_axis_detected);
    EXPECT_EQ(a.up_axis.letter(), e.up);
    EXPECT_EQ(a.up_axis.sign, 1);
    ASSERT_TRUE(a.variant.has_value());
    EXPECT_EQ(BodyModel::variantName(*a.variant), e.variant);
    EXPECT_GT(a.postures.validCount(), 0);
  }
  // Technical clusters only (no anatomical landmark): the clusters preset's approximate joints,
  // said in the warnings.
  for (const char* file : {"c3d/c3d.org/sample01/Eb015pi.c3d", "c3d/c3d.org/sample02/pc_real.c3d"}) {
    SCOPED_TRACE(file);
    const TrialAnalysis c = analyse(readData(file));
    ASSERT_NE(c.marker_set.set, nullptr);
    EXPECT_EQ(c.marker_set.set->name(), "clusters");
    EXPECT_EQ(c.marker_set.resolved, 7);
    ASSERT_TRUE(c.variant.has_value());
    EXPECT_EQ(*c.variant, PostureVariant::LowerBody);
    EXPECT_GT(c.postures.validCount(), 0);
    ASSERT_FALSE(c.warnings.empty());
    EXPECT_NE(c.warnings[0].find("clusters: "), std::string::npos) << c.warnings[0];
  }
  // MAC sample: knee and ankle markers are labelled but never valid; the wand triads stand in
  // (an approximation, warned), the head is missing: lower body.
  const TrialAnalysis mac = analyse(readData("c3d/c3d.org/sample06/MACsample.c3d"));
  ASSERT_NE(mac.marker_set.set, nullptr);
  EXPECT_EQ(mac.marker_set.set->name(), "helen-hayes");
  const auto missing = mac.marker_set.binding.missingJoints();
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0], Joint::Head);
  ASSERT_TRUE(mac.variant.has_value());
  EXPECT_EQ(*mac.variant, PostureVariant::LowerBody);
  bool warned = false;
  for (const auto& w : mac.warnings) warned = warned || w.find("wand triads") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(RealData, PosturesInvariantToRotationAboutVerticalAndHorizontalTranslation) {
  for (const char* file : {"c3d/c3d.org/sample32/vicon_zerowire.c3d", "amc/cmu/07_06.amc"}) {
    SCOPED_TRACE(file);
    const auto r = readData(file);
    const TrialAnalysis a = analyse(r);
    ASSERT_TRUE(a.variant);
    MarkerSequence moved = turned(r.markers, a.up_axis, 2.4, Eigen::Vector3d(5.0, 0.0, -3.0));
    TrialAnalyser::Options o;
    o.up_axis = a.up_axis;
    const TrialAnalysis b = TrialAnalyser(o).analyse(moved, r.timeOfRow(0), {});
    ASSERT_EQ(b.postures.frameCount(), a.postures.frameCount());
    ASSERT_EQ(b.postures.valid, a.postures.valid);
    double worst = 0.0;
    for (int f = 0; f < a.postures.frameCount(); ++f)
      if (a.postures.valid[f])
        worst = std::max(worst, (a.postures.values.row(f) - b.postures.values.row(f)).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, 1e-9);
    // Same strikes, too.
    ASSERT_EQ(a.detected_strikes.size(), b.detected_strikes.size());
    for (size_t i = 0; i < a.detected_strikes.size(); ++i)
      EXPECT_NEAR(a.detected_strikes[i].time_s, b.detected_strikes[i].time_s, 1e-9);
  }
}

// A 100 Hz trial decimated to 50 Hz gives the same 30 Hz postures as the 100 Hz original.
TEST(RealData, ResamplingFrom100And50HzAgrees) {
  const auto r = readData("c3d/btk/PiG_Motion-FlatFoot-Full.c3d");
  ASSERT_EQ(r.rate(), 100.0);
  MarkerSequence half;
  half.labels = r.markers.labels;
  half.rate_hz = 50.0;
  const int n = (r.frameCount() + 1) / 2;
  half.resize(n, r.markers.markerCount());
  for (int f = 0; f < n; ++f)
    for (int m = 0; m < r.markers.markerCount(); ++m)
      if (!r.markers.isMissing(2 * f, m)) half.setPosition(f, m, r.markers.position(2 * f, m));
  const TrialAnalysis a = TrialAnalyser().analyse(r.markers, r.timeOfRow(0), {});
  const TrialAnalysis b = TrialAnalyser().analyse(half, r.timeOfRow(0), {});
  ASSERT_EQ(a.postures.frameCount(), b.postures.frameCount());
  int compared = 0;
  double worst_angle = 0.0, worst_u = 0.0;
  for (int f = 0; f < a.postures.frameCount(); ++f) {
    if (!a.postures.valid[f] || !b.postures.valid[f]) continue;
    ++compared;
    worst_u = std::max(worst_u, std::abs(a.postures.values(f, 0) - b.postures.values(f, 0)));
    worst_angle = std::max(worst_angle,
                           (a.postures.values.row(f).tail(36) - b.postures.values.row(f).tail(36)).cwiseAbs().maxCoeff());
  }
  EXPECT_GE(compared, 80);
  std::printf("100 vs 50 Hz -> 30 Hz: %d frames, worst angle %.5f rad, worst u %.5f\n", compared, worst_angle, worst_u);
  // Tolerance: 0.01 rad (0.6 degrees) per angle, 0.0005 in u (measured: 0.0059 rad, 0.00002). The 30 Hz rows at multiples of
  // 1/10 s coincide with samples of both; the others are interpolated from 10 ms vs 20 ms spacing.
  EXPECT_LT(worst_angle, 0.01);
  EXPECT_LT(worst_u, 0.0005);
}

// Detected strikes against the annotated foot strikes (C3D EVENT, Motion Analysis RHS/LHS) of
// every annotated walking file. Measured: 43 annotated strikes have a detection within 0.3 s;
// 41 of them are within 2 frames at 30 Hz (66.7 ms); mean error -7.9 ms, worst 81 ms.
TEST(RealData, DetectedStrikesAgainstAnnotations) {
  const char* files[] = {"c3d/c3d.org/sample00_MotionAnalysisCorporation/Walk1.c3d",
                         "c3d/c3d.org/sample32/vicon_zerowire.c3d",
                         "c3d/ezc3d/Qualisys.c3d",
                         "c3d/btk/PiG_Motion-FlatFoot-Full.c3d",
                         "c3d/c3d.org/sample03/gait-pig.c3d",
                         "c3d/c3d.org/sample23/Vicon_analysis.c3d",
                         "c3d/btk/FunctionalWalk.c3d",
                         "c3d/c3d.org/sample00_Vicon/pyCGM2_lower_limb_CGM24_Walking01.c3d"};
  int matched = 0, within_two_frames = 0;
  double sum = 0.0, worst = 0.0;
  for (const char* file : files) {
    const auto r = readData(file);
    const TrialAnalysis a = analyse(r);
    for (bool right : {false, true}) {
      for (double ev : acquisition::footStrikeTimes(r, right)) {
        double best = 1e9;
        for (const auto& s : a.detected_strikes)
          if (s.right == right && std::abs(s.time_s - ev) < std::abs(best)) best = s.time_s - ev;
        if (std::abs(best) > 0.3) continue;  // no detection near it (trial edge or marker gap)
        ++matched;
        sum += best;
        worst = std::max(worst, std::abs(best));
        within_two_frames += std::abs(best) <= 2.0 / 30.0;
      }
    }
  }
  EXPECT_EQ(matched, 43);
  EXPECT_EQ(within_two_frames, 41);
  EXPECT_NEAR(sum / matched, -0.0079, 0.0005);
  EXPECT_LT(worst, 0.085);
}

TEST(RealData, StridesFromEventsOrDetected) {
  // PiG FlatFoot: right strikes 1.53, 2.54, 3.57, 4.59 s -> three strides from events.
  const TrialAnalysis pig = analyse(readData("c3d/btk/PiG_Motion-FlatFoot-Full.c3d"));
  ASSERT_EQ(pig.strides.size(), 3u);
  EXPECT_EQ(pig.strides[0].source, "events");
  EXPECT_NEAR(pig.strides[0].start_s, 1.53, 1e-6);
  EXPECT_NEAR(pig.strides[2].end_s, 4.59, 1e-6);
  EXPECT_EQ(pig.strides[0].first_frame, 2);  // (1.53 - 1.47) * 30: row 0 is frame 148 at 100 Hz
  EXPECT_EQ(pig.strides[2].last_frame, 94);
  // CMU walk without events: detected.
  const TrialAnalysis cmu = analyse(readData("amc/cmu/07_06.amc"));
  ASSERT_EQ(cmu.strides.size(), 2u);
  EXPECT_EQ(cmu.strides[0].source, "detected");
  EXPECT_NEAR(cmu.strides[0].end_s - cmu.strides[0].start_s, 1.15, 0.05);  // SOURCES.md: ~1.15 s
}
}  // namespace ASPACE_TEST_FILE
