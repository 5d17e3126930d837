#include "aspace/analysis/FootStrikeDetector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/SyntheticWalker.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/PostureExtractor.h"
#include "aspace/analysis/StrideSegmenter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;
using aspace::test::SyntheticWalker;

namespace {
// Times of the maxima of the closed-form heel-forward signal, found on a 10 kHz grid.
std::vector<double> trueStrikes(const SyntheticWalker& w, bool right, double duration) {
  std::vector<double> out;
  const double dt = 1e-4;
  for (double t = dt; t < duration - dt; t += dt) {
    const double a = w.heelForward(t - dt, right), b = w.heelForward(t, right), c = w.heelForward(t + dt, right);
    if (b > a && b >= c && b > 0.05) out.push_back(t);
  }
  return out;
}
}  // namespace

TEST(FootStrikeDetector, SyntheticStrikesWithinOneFrameAt30Hz) {
  SyntheticWalker w;
  w.yaw = 0.9;
  const int frames = 150;  // 5 s at 30 Hz
  MarkerSequence m = w.sequence(30.0, frames);
  MarkerSetChoice c = MarkerSetCatalog::choose(m.labels);
  PostureSequence p = PostureExtractor(c.binding, {}, 30.0).extractAll(m);
  FootStrikeDetector::Options plain;
  plain.contact_height_m = 0.0;  // plain Zeni: the closed form gives the peak times
  FootStrikeDetector d(plain);
  for (bool right : {false, true}) {
    const auto truth = trueStrikes(w, right, (frames - 1) / 30.0);
    const auto found = d.detect(p, right, 10.0);  // row 0 at t = 10 s
    ASSERT_EQ(found.size(), truth.size()) << right;
    for (size_t i = 0; i < truth.size(); ++i) EXPECT_NEAR(found[i] - 10.0, truth[i], 0.5 / 30.0);
  }
  EXPECT_EQ(d.detectAll(p, 0.0).size(), trueStrikes(w, false, 4.96).size() + trueStrikes(w, true, 4.96).size());
}

TEST(StrideSegmenter, StridesFromRightStrikes) {
  StrideSegmenter s;
  // Unsorted input, one duplicate (0.1 s) and one gap (3 s, a missed strike) are dropped.
  auto strides = s.segment({2.2, 1.1, 6.4, 2.3, 3.4}, 1.0, 200, "events");
  ASSERT_EQ(strides.size(), 2u);
  EXPECT_DOUBLE_EQ(strides[0].start_s, 1.1);
  EXPECT_DOUBLE_EQ(strides[0].end_s, 2.2);
  EXPECT_EQ(strides[0].first_frame, 3);  // (1.1 - 1.0) * 30
  EXPECT_EQ(strides[0].last_frame, 36);
  EXPECT_EQ(strides[0].source, "events");
  EXPECT_DOUBLE_EQ(strides[1].start_s, 2.3);
  EXPECT_EQ(strides[1].last_frame, 72);
  // A stride past the end of the sequence is dropped.
  EXPECT_TRUE(s.segment({1.1, 2.2}, 1.0, 30, "detected").empty());
}
}  // namespace ASPACE_TEST_FILE
