#include <gtest/gtest.h>

#include <cmath>

#include "aspace/analysis/PhaseAccuracy.h"

using namespace aspace::analysis;

TEST(PhaseAccuracy, PerfectTrackScoresZero) {
  PhaseAccuracyInput in;
  for (int f = 0; f < 90; ++f) {
    in.frame_time_s.push_back(f / 30.0);
    in.frame_phase.push_back(std::fmod(f / 30.0, 1.0));
  }
  in.annotated_strikes_s = {0.0, 1.0, 2.0};
  in.completion_times_s = {1.0, 2.0};
  in.keyframe_sequence = {0, 1, 2, 0, 1, 2};
  in.keyframe_count = 3;
  in.acquired_s = 0.4;
  PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  EXPECT_NEAR(r.phase_rmse_pct, 0.0, 1e-9);
  EXPECT_EQ(r.frames_scored, 60);
  EXPECT_EQ(r.annotated_strikes, 3);
  EXPECT_EQ(r.missed_strides, 1);     // the strike at 0 s has no completion event
  EXPECT_NEAR(r.acquire_s, 0.4, 1e-12);
  EXPECT_EQ(r.keyframe_order_errors, 0);
}

TEST(PhaseAccuracy, ConstantOffsetAndLateEventsAreMeasured) {
  PhaseAccuracyInput in;
  for (int f = 0; f < 60; ++f) {
    in.frame_time_s.push_back(f / 30.0);
    in.frame_phase.push_back(std::fmod(f / 30.0 + 0.05, 1.0));
  }
  in.annotated_strikes_s = {0.0, 1.0, 1.9};
  in.completion_times_s = {0.01, 1.03, 1.92};
  in.keyframe_sequence = {0, 2, 0};
  in.keyframe_count = 3;
  PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  // Phase error 5% in the first stride; in the second the truth runs at 1/0.9 cycles/s.
  EXPECT_GT(r.phase_rmse_pct, 4.0);
  EXPECT_EQ(r.annotated_strikes, 3);
  EXPECT_NEAR(r.stride_start_error_ms, 20.0, 1e-6);  // median of 10, 30 and 20 ms
  EXPECT_EQ(r.missed_strides, 0);
  EXPECT_EQ(r.keyframe_order_errors, 1);  // 0 -> 2 skips one; 2 -> 0 is the successor
  EXPECT_EQ(r.acquire_s, -1);
}
