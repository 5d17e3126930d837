// The scoring protocol of docs/accuracy.md on tracks whose errors are known by construction.
#include <gtest/gtest.h>

#include <cmath>

#include "aspace/analysis/PhaseAccuracy.h"
#include "aspace/analysis/SampleStatistics.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;

namespace {
PhaseAccuracyInput track(int frames, double offset) {
  PhaseAccuracyInput in;
  for (int f = 0; f < frames; ++f) {
    in.frame_time_s.push_back(f / 30.0);
    in.frame_phase.push_back(std::fmod(f / 30.0 + offset, 1.0));
  }
  return in;
}
}  // namespace

TEST(PhaseAccuracy, PerfectTrackScoresZeroFromTheFirstLockIncludingBeyondTheLastStrike) {
  PhaseAccuracyInput in = track(90, 0.0);
  in.truth_strikes_s = {0.0, 1.0, 2.0};
  in.completion_times_s = {1.0, 2.0};
  in.keyframe_sequence = {0, 1, 2, 0, 1, 2};
  in.keyframe_count = 3;
  in.acquired_s = 0.4;
  PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  EXPECT_NEAR(r.phase_rmse_pct, 0.0, 1e-9);
  EXPECT_EQ(r.frames_scored, 78);      // 0.4 s onwards; after 2 s the truth runs on with the last stride
  EXPECT_EQ(r.annotated_strikes, 2);   // the strike at 0 s came before the lock
  EXPECT_EQ(r.missed_strides, 0);
  EXPECT_EQ(r.extra_strides, 0);
  EXPECT_EQ(r.truth_strides, 2);
  EXPECT_EQ(r.stride_phase_rmse_pct.size(), 2u);
  EXPECT_NEAR(r.acquire_s, 0.4, 1e-12);
  EXPECT_EQ(r.keyframe_order_errors, 0);
  EXPECT_TRUE(r.unscored_reason.empty());
}

TEST(PhaseAccuracy, FramesBeforeTheFirstStrikeTakeTheFirstStridesDuration) {
  // Strikes at 1.2 and 2.2 s: the frames from the lock at 0.3 s to 1.2 s are scored against a
  // stride of 1 s that began at 0.2 s, so a tracker with phase = t mod 1 is 0.2 cycles off there.
  PhaseAccuracyInput in = track(66, 0.0);
  in.truth_strikes_s = {1.2, 2.2};
  in.acquired_s = 0.3;
  EXPECT_NEAR(PhaseAccuracy::truthPhase(in.truth_strikes_s, 0.7), 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(PhaseAccuracy::truthPhase(in.truth_strikes_s, 0.1)));  // more than a stride before
  const PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  EXPECT_EQ(r.frames_scored, 66 - 9);
  EXPECT_NEAR(r.phase_rmse_pct, 20.0, 1e-6);
}

TEST(PhaseAccuracy, ConstantOffsetLateAndExtraEventsAreMeasuredWithTheirSign) {
  PhaseAccuracyInput in = track(100, 0.05);
  in.truth_strikes_s = {0.0, 1.0, 1.9, 2.9};
  in.completion_times_s = {1.03, 1.42, 1.88, 2.95};  // 1.42: a stride the walker did not take
  in.keyframe_sequence = {0, 2, 0};
  in.keyframe_count = 3;
  in.acquired_s = 0.0;
  PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  EXPECT_GT(r.phase_rmse_pct, 4.0);
  EXPECT_EQ(r.annotated_strikes, 4);  // the strike at 0 s has no completion: the tracker locked at it
  EXPECT_EQ(r.missed_strides, 1);
  EXPECT_EQ(r.extra_strides, 1);
  ASSERT_EQ(r.stride_start_errors_ms.size(), 3u);
  EXPECT_NEAR(r.stride_start_errors_ms[0], 30.0, 1e-6);
  EXPECT_NEAR(r.stride_start_errors_ms[1], -20.0, 1e-6);
  EXPECT_NEAR(r.stride_start_errors_ms[2], 50.0, 1e-6);
  EXPECT_NEAR(r.stride_start_error_ms, 30.0, 1e-6);   // median of |30|, |-20|, |50|
  EXPECT_NEAR(r.stride_start_bias_ms, 30.0, 1e-6);    // median of the signed errors
  EXPECT_NEAR(r.stride_start_p95_ms, 48.0, 1e-6);     // between 30 and 50
  EXPECT_EQ(r.keyframe_order_errors, 1);  // 0 -> 2 skips one; 2 -> 0 is the successor
}

TEST(PhaseAccuracy, AStrideTheTruthMissedIsLeftUnscoredNotCountedAgainstTheTracker) {
  PhaseAccuracyInput in = track(180, 0.0);
  in.truth_strikes_s = {0.0, 1.0, 2.0, 4.0, 5.0};  // the strike at 3 s is missing from the truth
  in.completion_times_s = {1.0, 2.0, 3.0, 4.0, 5.0};
  in.acquired_s = 0.0;
  const auto gaps = PhaseAccuracy::truthGaps(in.truth_strikes_s);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].first, 2.0);
  const PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  EXPECT_EQ(r.extra_strides, 0);
  EXPECT_EQ(r.truth_strides, 3);
  EXPECT_NEAR(r.phase_rmse_pct, 0.0, 1e-9);
  EXPECT_EQ(r.frames_scored, 180 - 60);  // the 2 s between 2 and 4 s are not scored
}

TEST(PhaseAccuracy, UnscoredTrialsSayWhyAndNeverScoreZero) {
  PhaseAccuracyInput in = track(60, 0.0);
  in.acquired_s = 0.2;
  PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  EXPECT_EQ(r.phase_rmse_pct, -1);
  EXPECT_EQ(r.unscored_reason, "no truth strikes");
  in.truth_strikes_s = {0.5};
  EXPECT_EQ(PhaseAccuracy::compute(in).unscored_reason, "one truth strike (a stride needs two)");
  in.truth_strikes_s = {0.5, 1.5};
  in.acquired_s = -1;
  r = PhaseAccuracy::compute(in);
  EXPECT_EQ(r.unscored_reason, "the tracker never locked");
  EXPECT_EQ(r.phase_rmse_pct, -1);
  EXPECT_EQ(r.frames_scored, 0);
}

TEST(EventMatch, NearestPairsFirstEachUsedOnce) {
  const EventMatch m = EventMatch::match({1.0, 2.0, 3.0}, {0.95, 1.02, 2.5, 3.1}, 0.2, 0.0, 10.0);
  ASSERT_EQ(m.errors_s.size(), 2u);
  EXPECT_NEAR(m.errors_s[0], 0.02, 1e-12);  // 1.02 beats 0.95
  EXPECT_NEAR(m.errors_s[1], 0.1, 1e-12);
  EXPECT_EQ(m.missed, 1);  // 2.0: 2.5 is too far
  EXPECT_EQ(m.extra, 2);   // 0.95 and 2.5
}

TEST(SampleStatistics, MeanSdPercentilesAndABootstrapIntervalAroundTheMean) {
  const std::vector<double> v = {10, 12, 9, 14, 11, 13, 10, 12};
  const SampleSummary s = SampleStatistics::summarise(v);
  EXPECT_EQ(s.n, 8);
  EXPECT_NEAR(s.mean, 11.375, 1e-12);
  EXPECT_NEAR(s.sd, 1.6850180, 1e-6);  // sqrt(19.875 / 7)
  EXPECT_NEAR(s.median, 11.5, 1e-12);
  ASSERT_TRUE(s.has_ci);
  EXPECT_LT(s.ci_low, s.mean);
  EXPECT_GT(s.ci_high, s.mean);
  EXPECT_GT(s.ci_low, 10.0);  // the SE is 0.6: the interval is about ±1.2
  EXPECT_LT(s.ci_high, 12.8);
  const SampleSummary again = SampleStatistics::summarise(v);
  EXPECT_EQ(again.ci_low, s.ci_low);  // fixed seed: a report reruns to the same numbers
  EXPECT_FALSE(SampleStatistics::summarise({1.0, 2.0}).has_ci);
  EXPECT_NEAR(SampleStatistics::percentile({1, 2, 3, 4, 5}, 0.95), 4.8, 1e-12);
}
}  // namespace ASPACE_TEST_FILE
