// The kinematic truth (VerticalContactDetector): exact on a height curve whose contacts are known,
// and on real files against their annotated strikes (golden values: docs/accuracy.md validates it
// on every annotated file); annotated foot offs are read like the strikes.
#include "aspace/analysis/VerticalContactDetector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::analysis;

namespace {
// A heel that lands at t = 1.1 + k (1 s strides): in swing it rises to 20 cm, comes down, dips 3 mm
// on impact and settles at 2 cm until heel-off at 0.4 s into the stride.
double heelHeight(double t) {
  const double s = t - std::floor(t - 0.1) - 0.1;  // time since the last contact at 0.1 + k
  if (s < 0.03) return 0.02 - 0.003 * std::sin(M_PI * s / 0.03);  // the impact dip
  if (s < 0.4) return 0.02;
  return 0.02 + 0.18 * std::pow(std::sin(M_PI * (s - 0.4) / 0.6), 2);  // swing
}

std::vector<double> sample(double rate, double duration) {
  std::vector<double> h;
  for (int i = 0; i < static_cast<int>(duration * rate); ++i) h.push_back(heelHeight(i / rate));
  return h;
}

struct Real {
  acquisition::Recording rec;
  TrialAnalysis analysis;
};
Real readAtOwnRate(const std::string& rel) {
  Real r{acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/" + rel), {}};
  TrialAnalyser::Options o;
  o.rate_hz = r.rec.rate();
  o.declared_up_axis = r.rec.declared_up_axis;
  r.analysis = TrialAnalyser(o).analyse(r.rec.markers, r.rec.timeOfRow(0), {});
  return r;
}
}  // namespace

TEST(VerticalContactDetector, FindsTheLandingOfAKnownHeelCurveAtEveryRate) {
  const VerticalContactDetector d;
  for (double rate : {50.0, 100.0, 200.0}) {
    const auto strikes = d.detect(sample(rate, 5.0), rate, 10.0, true);
    // Contacts at 1.1, 2.1, 3.1, 4.1 s (0.1 s has no swing before it; 5.1 s is past the end).
    ASSERT_EQ(strikes.size(), 4u) << rate;
    for (std::size_t k = 0; k < strikes.size(); ++k) {
      // Within 1 mm of the 17 mm floor of the dip: on its way down, 7 ms after contact (at 50 Hz
      // linear interpolation between samples 20 ms apart puts it at 15 ms).
      EXPECT_GT(strikes[k], 10.0 + 1.1 + k) << rate;
      EXPECT_LT(strikes[k], 10.0 + 1.1 + k + 0.020) << rate;
    }
  }
}

TEST(VerticalContactDetector, NoContactsWithoutASwingOrFromGaps) {
  const VerticalContactDetector d;
  EXPECT_TRUE(d.detect(std::vector<double>(300, 0.02), 100.0, 0.0, true).empty());  // a standing heel
  std::vector<double> h = sample(100.0, 5.0);
  for (int i = 105; i < 125; ++i) h[i] = NAN;  // the landing at 1.1 s is not recorded
  const auto strikes = d.detect(h, 100.0, 0.0, true);
  ASSERT_EQ(strikes.size(), 3u);
  EXPECT_NEAR(strikes[0], 2.1, 0.015);
}

TEST(VerticalContactDetector, AgreesWithTheAnnotatedStrikesOfARealTrial) {
  // BTK FunctionalWalk (Vicon, heel markers, 120 Hz): 3 right and 3 left annotated strikes.
  const Real r = readAtOwnRate("c3d/btk/FunctionalWalk.c3d");
  const VerticalContactDetector d;
  ASSERT_TRUE(VerticalContactDetector::usesHeel(r.analysis.postures, true));
  for (bool right : {true, false}) {
    const auto annotated = acquisition::footStrikeTimes(r.rec, right);
    const auto found = d.detect(r.analysis.postures, right, r.rec.timeOfRow(0));
    ASSERT_EQ(annotated.size(), 3u);
    for (double a : annotated) {
      double best = 1e9;
      for (double f : found) best = std::fabs(f - a) < std::fabs(best) ? f - a : best;
      // docs/accuracy.md: on this file the kinematic strikes are 5-26 ms before the annotations.
      EXPECT_LT(best, 0.0) << a;
      EXPECT_GT(best, -0.030) << a;
    }
  }
}

TEST(GaitEvents, FootOffsFromC3dEventsAndMotionAnalysisCodes) {
  const auto vicon = acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/c3d/btk/FunctionalWalk.c3d");
  EXPECT_EQ(acquisition::footOffTimes(vicon, true).size(), 2u);
  EXPECT_EQ(acquisition::footOffTimes(vicon, false).size(), 3u);
  const auto mac = acquisition::readRecording(std::string(ASPACE_DATA_DIR) +
                                              "/c3d/c3d.org/sample00_MotionAnalysisCorporation/Walk1.c3d");
  EXPECT_EQ(acquisition::footOffTimes(mac, true).size(), 2u);   // RTO
  EXPECT_EQ(acquisition::footOffTimes(mac, false).size(), 2u);  // LTO
  EXPECT_EQ(acquisition::footStrikeTimes(mac, true).size(), 2u);  // RHS
  for (double t : acquisition::footOffTimes(mac, true)) EXPECT_GT(t, 0.0);
}
}  // namespace ASPACE_TEST_FILE
