// The causal heel-peak detector against the offline Zeni rule on the same real joints, its gap
// handling, and the heel-peak phases it gives on real strides (StrikePhaseEstimator).
#include "aspace/analysis/OnlineStrikeDetector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/FootStrikeDetector.h"
#include "aspace/analysis/StrikePhaseEstimator.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::analysis;

namespace {
struct Trial {
  acquisition::Recording recording;
  TrialAnalysis analysis;
  double t0 = 0;
};

Trial analyse(const std::string& rel) {
  Trial t;
  t.recording = acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/" + rel);
  t.t0 = t.recording.timeOfRow(0);
  t.analysis = TrialAnalyser().analyse(t.recording.markers, t.t0, acquisition::footStrikeTimes(t.recording, true));
  return t;
}

std::vector<double> causalPeaks(const Trial& t, bool right) {
  const PostureSequence& p = t.analysis.postures;
  const bool heel = FootStrikeDetector::prefersHeel(p, right);
  OnlineStrikeDetector d;
  std::vector<double> out;
  for (std::size_t f = 0; f < p.joints.size(); ++f)
    if (d.update(StrikePhaseEstimator::forwardDistance(p.joints[f], right, heel), t.t0 + f / p.rate_hz))
      out.push_back(d.peakTime());
  return out;
}
}  // namespace

TEST(OnlineStrikeDetector, FindsTheOfflineZeniPeaksOneFrameLateOnRealWalks) {
  // Plain Zeni offline (no contact refinement) sees the same peaks, with look-ahead; causally each
  // is found when the next frame arrives, at the same sub-frame time.
  FootStrikeDetector::Options plain;
  plain.contact_height_m = 0;
  for (const char* file : {"amc/cmu/35_01.amc", "amc/cmu/07_05.amc", "amc/cmu/02_01.amc", "c3d/btk/Gait.c3d",
                           "c3d/c3d.org/sample03/gait-pig.c3d"}) {
    const Trial t = analyse(file);
    for (bool right : {true, false}) {
      const std::vector<double> offline = FootStrikeDetector(plain).detect(t.analysis.postures, right, t.t0);
      const std::vector<double> online = causalPeaks(t, right);
      ASSERT_FALSE(offline.empty()) << file;
      EXPECT_EQ(online.size(), offline.size()) << file << (right ? " right" : " left");
      for (double s : offline) {
        double best = 1e9;
        for (double c : online) best = std::min(best, std::fabs(c - s));
        EXPECT_LT(best, 1e-9) << file << " peak at " << s;
      }
    }
  }
}

TEST(OnlineStrikeDetector, AGapBreaksTheWindowAndNothingIsInventedAcrossIt) {
  OnlineStrikeDetector d;
  const double dt = 1 / 30.0;
  // Rising, then a gap at the top, then falling: no three consecutive samples hold the peak.
  EXPECT_FALSE(d.update(-0.2, 0 * dt));
  EXPECT_FALSE(d.update(0.1, 1 * dt));
  EXPECT_FALSE(d.update(0.3, 2 * dt));
  EXPECT_FALSE(d.update(NAN, 3 * dt));
  EXPECT_FALSE(d.update(0.25, 4 * dt));
  EXPECT_FALSE(d.update(0.1, 5 * dt));
  // A clean peak after the gap is found, one frame late, at the parabola's vertex.
  EXPECT_FALSE(d.update(-0.2, 30 * dt));
  EXPECT_FALSE(d.update(0.2, 31 * dt));
  EXPECT_FALSE(d.update(0.3, 32 * dt));
  EXPECT_TRUE(d.update(0.2, 33 * dt));
  EXPECT_NEAR(d.peakTime(), 32 * dt, 1e-12);
  // Within the refractory interval a second peak is ignored.
  EXPECT_FALSE(d.update(0.35, 34 * dt));
  EXPECT_FALSE(d.update(0.1, 35 * dt));
}

TEST(StrikePhaseEstimator, HeelPeaksSitJustBeforeTheStrikeAndAtMidCycle) {
  // CMU 35_01: right heel farthest forward shortly before the (contact-refined) right strike, left
  // about half a cycle later; the circular aggregate of the strides' phases.
  const Trial t = analyse("amc/cmu/35_01.amc");
  ASSERT_EQ(t.analysis.strides.size(), 2u);
  const auto right = StrikePhaseEstimator::strideHeelPeaks(t.analysis.postures, t.t0, t.analysis.strides, true);
  const auto left = StrikePhaseEstimator::strideHeelPeaks(t.analysis.postures, t.t0, t.analysis.strides, false);
  ASSERT_EQ(right.size(), 2u);
  const HeelPeakPhase r = StrikePhaseEstimator::aggregate(right), l = StrikePhaseEstimator::aggregate(left);
  EXPECT_EQ(r.strides, 2);
  EXPECT_EQ(l.strides, 2);
  EXPECT_GT(r.phase, 0.9);
  EXPECT_LT(r.phase, 1.0);
  EXPECT_GT(l.phase, 0.4);
  EXPECT_LT(l.phase, 0.55);
  EXPECT_LT(r.sd, 0.03);
  // Aggregation is circular: 0.98 and 0.02 average to 0, not 0.5.
  const HeelPeakPhase wrap = StrikePhaseEstimator::aggregate({0.98, 0.02, NAN});
  EXPECT_EQ(wrap.strides, 2);
  EXPECT_LT(std::min(wrap.phase, 1 - wrap.phase), 1e-12);
  EXPECT_NEAR(wrap.sd, 0.02, 1e-4);
  EXPECT_FALSE(StrikePhaseEstimator::aggregate({NAN}).known());
}
}  // namespace ASPACE_TEST_FILE
