#include "aspace/analysis/Resampler.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/SyntheticWalker.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;

TEST(Resampler, FrameCountsAndExactSamples) {
  Resampler r(30.0);
  EXPECT_EQ(r.outputFrames(101, 100.0), 31);  // 1.00 s span -> 0..30
  EXPECT_EQ(r.outputFrames(100, 100.0), 30);  // 0.99 s
  EXPECT_EQ(r.outputFrames(0, 100.0), 0);
  EXPECT_EQ(r.outputFrames(10, 0.0), 0);
  EXPECT_EQ(r.outputFrames(10, 1e-6), 0);  // a corrupt rate must not size a huge output
  EXPECT_EQ(r.outputFrames(10, std::nan("")), 0);
  aspace::test::SyntheticWalker w;
  MarkerSequence in = w.sequence(120.0, 121);
  MarkerSequence out = r.resample(in);
  ASSERT_EQ(out.frameCount(), 31);
  EXPECT_EQ(out.rate_hz, 30.0);
  // Every 4th input row coincides with an output row and is copied exactly.
  for (int k = 0; k < 31; ++k) EXPECT_EQ(out.position(k, 3), in.position(4 * k, 3));
}

TEST(Resampler, CubicAccuracyOnSmoothMotion) {
  aspace::test::SyntheticWalker w;
  Resampler r(30.0);
  MarkerSequence out = r.resample(w.sequence(100.0, 300));
  MarkerSequence truth = w.sequence(30.0, out.frameCount());
  ASSERT_EQ(out.frameCount(), 90);
  // Catmull-Rom error is O(h^3 * x'''); at 100 Hz with 0.9 m/s^3-scale motion, well below 1 mm.
  EXPECT_LT((out.positions - truth.positions).cwiseAbs().maxCoeff(), 2e-4);
}

TEST(Resampler, ShortGapsBridgedLongGapsStayMissing) {
  aspace::test::SyntheticWalker w;
  MarkerSequence in = w.sequence(100.0, 200);
  const int m = 5;
  for (int f = 50; f < 55; ++f) in.setMissing(f, m);    // 0.05 s: bridged
  for (int f = 100; f < 140; ++f) in.setMissing(f, m);  // 0.40 s: stays missing
  Resampler r(30.0, 0.1);
  MarkerSequence out = r.resample(in);
  MarkerSequence truth = w.sequence(30.0, out.frameCount());
  // Output row 16 is at input row 53.3 (inside the short gap): interpolated.
  ASSERT_FALSE(out.isMissing(16, m));
  EXPECT_LT((out.position(16, m) - truth.position(16, m)).norm(), 0.01);
  // Rows 30..41 lie at input rows 100..136.7: missing, NaN.
  for (int k = 30; k <= 41; ++k) {
    EXPECT_TRUE(out.isMissing(k, m)) << k;
    EXPECT_TRUE(std::isnan(out.positions(k, 3 * m)));
  }
  EXPECT_FALSE(out.isMissing(29, m));  // input row 96.7: before the gap
  EXPECT_FALSE(out.isMissing(42, m));  // input row 140: first valid after the gap
}
}  // namespace ASPACE_TEST_FILE
