// Phase tracker on a synthetic reference cycle whose truth is known exactly. Real-data accuracy
// (leave one walker out) is measured by `aspace evaluate` and its tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "aspace/analysis/PhaseTracker.h"
#include "common/AllocationCounter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;


namespace {
constexpr double kTwoPi = 6.283185307179586;

Eigen::Vector3d cycle(double phase) {
  return {std::cos(kTwoPi * phase), std::sin(kTwoPi * phase), 0.5 * std::cos(2 * kTwoPi * phase)};
}

PhaseReference makeReference(int bins = 100) {
  PhaseReference ref;
  ref.samples.resize(bins, 3);
  for (int i = 0; i < bins; ++i) ref.samples.row(i) = cycle(static_cast<double>(i) / bins).transpose();
  ref.weights = Eigen::Vector3d::Constant(1.0 / (0.05 * 0.05));
  ref.keyframe_phase = {0.1, 0.35, 0.6, 0.85};
  ref.keyframe_arc = {0.12, 0.36, 0.61, 0.86};
  return ref;
}

double circularError(double a, double b) {
  double d = std::fabs(a - b);
  return std::min(d, 1.0 - d);
}

struct TrackRun {
  std::vector<PhaseTrackerEvent> events;
  std::vector<double> errors;  // after acquisition
  double acquired_at = -1;
};

TrackRun track(PhaseTracker& tracker, double stride_hz, double start_phase, double seconds, double noise,
          unsigned seed = 1, double gap_from = -1, double gap_to = -1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  TrackRun run;
  const int frames = static_cast<int>(seconds * 30);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    const double truth = start_phase + stride_hz * t;
    if (t >= gap_from && t < gap_to) continue;  // frames never arrive
    Eigen::Vector3d y = cycle(truth) + Eigen::Vector3d(n(rng), n(rng), n(rng));
    const PhaseEstimate& e = tracker.update(y.data(), t);
    for (const auto& ev : tracker.events()) run.events.push_back(ev);
    if (e.status == TrackingStatus::Locked) {
      if (run.acquired_at < 0) run.acquired_at = t;
      run.errors.push_back(circularError(e.phase, truth - std::floor(truth)));
    }
  }
  return run;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 1.0 : std::sqrt(s / v.size());
}
}  // namespace

TEST(PhaseTracker, RejectsUnusableReference) {
  PhaseReference ref = makeReference();
  ref.weights.resize(2);
  EXPECT_THROW(PhaseTracker{ref}, std::invalid_argument);
  ref = makeReference();
  ref.keyframe_phase = {0.5, 0.2, 0.7, 0.9};
  EXPECT_THROW(PhaseTracker{ref}, std::invalid_argument);
}

TEST(PhaseTracker, AcquiresFromAnyStartAndTracksWithinTwoPercent) {
  for (double start : {0.0, 0.27, 0.5, 0.81}) {
    PhaseTracker tracker(makeReference());
    TrackRun run = track(tracker, 0.9, start, 12.0, 0.03);
    ASSERT_GE(run.acquired_at, 0) << "start " << start;
    EXPECT_LT(run.acquired_at, 1.5) << "start " << start;
    EXPECT_LT(rms(run.errors), 0.02) << "start " << start;
  }
}

TEST(PhaseTracker, FollowsWalkersTwentyPercentFasterAndSlower) {
  for (double hz : {0.72, 0.9, 1.08}) {
    PhaseTracker tracker(makeReference());
    TrackRun run = track(tracker, hz, 0.4, 15.0, 0.03, 7);
    EXPECT_LT(rms(run.errors), 0.02) << hz << " Hz";
    EXPECT_NEAR(tracker.estimate().stride_hz, hz, 0.05 * hz);
  }
}

TEST(PhaseTracker, StrideCompletionsAreTimedBetweenFramesAndEventsComeInOrder) {
  PhaseTracker tracker(makeReference());
  const double hz = 0.9, start = 0.3;
  TrackRun run = track(tracker, hz, start, 12.0, 0.01, 3);
  std::vector<double> completions;
  int expected_keyframe = -1;
  double last_time = -1;
  for (const auto& e : run.events) {
    EXPECT_GE(e.time_s, last_time);
    last_time = e.time_s;
    if (e.kind == PhaseTrackerEvent::Kind::StrideCompleted) {
      completions.push_back(e.time_s);
      if (completions.size() > 1) {
        EXPECT_NEAR(e.stride_duration_s, 1.0 / hz, 0.03);
      }
      expected_keyframe = 0;
    } else if (e.kind == PhaseTrackerEvent::Kind::KeyFrame && expected_keyframe >= 0) {
      EXPECT_EQ(e.keyframe, expected_keyframe);
      expected_keyframe = (expected_keyframe + 1) % 4;
    }
  }
  // True foot strikes: start + hz t = integer.
  ASSERT_GE(completions.size(), 9u);
  for (double t : completions) {
    const double cycles = start + hz * t;
    const double truth = (std::round(cycles) - start) / hz;
    EXPECT_NEAR(t, truth, 0.02) << "a stride completion further than 20 ms from the true strike";
  }
  EXPECT_EQ(tracker.estimate().stride_index, static_cast<std::int64_t>(completions.size()));
}

TEST(PhaseTracker, CoastsThroughShortGapsAndReacquiresAfterLongOnes) {
  PhaseTracker tracker(makeReference());
  TrackRun shortGap = track(tracker, 0.9, 0.1, 10.0, 0.02, 5, 4.0, 4.3);
  bool lost = false;
  for (const auto& e : shortGap.events) lost |= e.kind == PhaseTrackerEvent::Kind::TrackingLost;
  EXPECT_FALSE(lost) << "a 0.3 s gap must be bridged";
  EXPECT_LT(rms(shortGap.errors), 0.02);

  PhaseTracker again(makeReference());
  TrackRun longGap = track(again, 0.9, 0.1, 12.0, 0.02, 5, 4.0, 6.0);
  int lostCount = 0, acquiredCount = 0;
  for (const auto& e : longGap.events) {
    lostCount += e.kind == PhaseTrackerEvent::Kind::TrackingLost;
    acquiredCount += e.kind == PhaseTrackerEvent::Kind::TrackingAcquired;
  }
  EXPECT_EQ(lostCount, 1);
  EXPECT_EQ(acquiredCount, 2);
  EXPECT_LT(rms(longGap.errors), 0.03);
}

TEST(PhaseTracker, FramesWithoutPostureCoastAndReportNoDistance) {
  PhaseTracker tracker(makeReference());
  track(tracker, 0.9, 0.0, 5.0, 0.02);
  const PhaseEstimate& e = tracker.update(nullptr, 5.0);
  EXPECT_EQ(e.status, TrackingStatus::Coasting);
  EXPECT_EQ(e.distance, -1);
}

TEST(PhaseTracker, AllocatesNothingPerFrame) {
  PhaseTracker tracker(makeReference());
  Eigen::Vector3d y = cycle(0.2);
  tracker.update(y.data(), 0.0);
  if (!aspace::testing::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable under ASan";
  {
    aspace::testing::AllocationCounter probe;
    std::vector<double> v(10);  // the counter must see an allocation
    EXPECT_GE(probe.count(), 1);
  }
  aspace::testing::AllocationCounter counter;
  for (int f = 1; f < 300; ++f) {
    y = cycle(0.2 + 0.03 * f);
    tracker.update(y.data(), f / 30.0);
    tracker.update(nullptr, f / 30.0 + 0.01);
  }
  EXPECT_EQ(counter.count(), 0);
}

TEST(PhaseReference, ArcAtPhaseInterpolatesBetweenKeyFramesCyclically) {
  PhaseReference ref = makeReference();
  EXPECT_NEAR(ref.arcAtPhase(0.1), 0.12, 1e-12);
  EXPECT_NEAR(ref.arcAtPhase(0.225), 0.24, 1e-12);
  // Segment from 0.85 (arc 0.86) wrapping to 0.1 (arc 0.12): phase 0.975 is half way.
  EXPECT_NEAR(ref.arcAtPhase(0.975), 0.99, 1e-12);
}

TEST(PhaseTracker, ObservationFromAFlatBeliefLocksOntoItsPhaseCarriedForward) {
  PhaseTracker tracker(makeReference());
  tracker.update(nullptr, 0.0);
  // Observed phase 0.30 one frame ago: each frequency row carries it forward by f / 30.
  const PhaseObservation seen{0.30, 0.0, 0.01};
  const PhaseEstimate& e = tracker.update(nullptr, 1 / 30.0, std::span<const PhaseObservation>(&seen, 1));
  const PhaseTrackerConfig& c = tracker.config();
  EXPECT_GE(e.phase, 0.30 + c.min_stride_hz / 30 - 0.01);
  EXPECT_LE(e.phase, 0.30 + c.max_stride_hz / 30 + 0.01);
  EXPECT_GT(e.confidence, 0.9);
}

TEST(PhaseTracker, HeelObservationsRemoveAPostureBias) {
  // A walker whose posture runs 6 % of a cycle ahead of the reference (another walker's style),
  // with a heel event at the true phase 0.95 of each cycle, reported one frame late.
  auto run = [](bool observe) {
    // A likelihood as wide as on real walkers (the synthetic cycle's is far sharper).
    PhaseTrackerConfig config;
    config.likelihood_scale = 0.002;
    PhaseTracker tracker(makeReference(), config);
    const double hz = 0.9, bias = 0.06;
    std::vector<double> errors;
    double last_event = -1;
    for (int f = 0; f < 30 * 12; ++f) {
      const double t = f / 30.0, truth = 0.2 + hz * t;
      const Eigen::Vector3d y = cycle(truth + bias);
      PhaseObservation o{0.95, 0, 0.015};
      int count = 0;
      const double k = std::floor(truth - 0.95);  // last cycle index whose event at 0.95 has passed
      const double event_t = (k + 0.95 - 0.2) / hz;
      if (observe && event_t > last_event && event_t < t - 1e-9 && event_t >= 0) {
        o.time_s = event_t;
        last_event = event_t;
        count = 1;
      }
      const PhaseEstimate& e = tracker.update(y.data(), t, std::span<const PhaseObservation>(&o, count));
      if (t > 3) {
        double d = e.phase - (truth - std::floor(truth));
        d -= std::round(d);
        errors.push_back(d);
      }
    }
    double mean = 0;
    for (double d : errors) mean += d / static_cast<double>(errors.size());
    return mean;
  };
  const double alone = run(false), fused = run(true);
  EXPECT_NEAR(alone, 0.06, 0.01);   // the posture alone carries the bias
  EXPECT_LT(std::fabs(fused), 0.5 * std::fabs(alone)) << "alone " << alone << ", fused " << fused;
  std::printf("posture bias alone %.4f, with heel observations %.4f\n", alone, fused);
}

namespace {
// The tracker's recursion written out densely in double precision, one step at a time, with the
// belief normalised after every frame: the oracle for the fused, lazily normalised, single-precision
// implementation.
struct DenseBelief {
  const PhaseTrackerTables& t;
  Eigen::MatrixXd p;
  explicit DenseBelief(const PhaseTrackerTables& tables)
      : t(tables), p(Eigen::MatrixXd::Constant(tables.rows(), tables.phaseBins(), 1.0 / (tables.rows() * tables.phaseBins()))) {}

  void predict() {
    const int rows = t.rows(), n = t.phaseBins();
    Eigen::MatrixXd s(rows, n);
    for (int r = 0; r < rows; ++r)
      for (int i = 0; i < n; ++i) {
        double v = 0;
        for (int k = 0; k < 4; ++k) v += t.tap(r, k) * p(r, ((i - t.tapOffset(r) - k) % n + n) % n);
        s(r, i) = v;
      }
    const double mu = t.config().frequency_drift;
    for (int r = 0; r < rows; ++r)
      p.row(r) = (1 - 2 * mu) * s.row(r) + mu * (s.row(std::max(r - 1, 0)) + s.row(std::min(r + 1, rows - 1)));
  }
  void likelihood(const double* y) {
    const PhaseReference& ref = t.reference();
    Eigen::VectorXd d(t.phaseBins());
    for (int i = 0; i < t.phaseBins(); ++i) {
      d[i] = 0;
      for (int k = 0; k < ref.dimensions(); ++k) d[i] += ref.weights[k] * std::pow(ref.samples(i, k) - y[k], 2);
    }
    for (int i = 0; i < t.phaseBins(); ++i) p.col(i) *= std::exp(-0.5 * t.config().likelihood_scale * (d[i] - d.minCoeff()));
  }
  void observe(const PhaseObservation& o, double time_s) {
    const int n = t.phaseBins();
    const double tail = t.config().observation_tail;
    const double peak = (1 - tail) / (o.sd * std::sqrt(kTwoPi)) / tail;
    const int half = static_cast<int>(std::ceil(4 * o.sd * n));
    for (int r = 0; r < t.rows(); ++r) {
      double centre = o.phase + t.frequencies()[r] * (time_s - o.time_s);
      centre = (centre - std::floor(centre)) * n;
      const int c = static_cast<int>(std::lround(centre));
      p.row(r) *= tail;
      for (int i = c - half; i <= c + half; ++i) {
        const double z = (i - centre) / n / o.sd;
        p(r, (i % n + n) % n) *= 1 + peak * std::exp(-0.5 * z * z);
      }
    }
  }
  void normalise() {
    const double floor = t.config().belief_floor;
    p = p * ((1 - floor) / p.sum()) + Eigen::MatrixXd::Constant(p.rows(), p.cols(), floor / p.size());
  }
  Eigen::VectorXd marginal() const { return p.colwise().sum().transpose(); }
  double strideHz() const { return p.rowwise().sum().dot(t.frequencies()); }
};
}  // namespace

TEST(PhaseTracker, MatchesTheBeliefRecursionWrittenOut) {
  PhaseTrackerConfig config;
  config.frequency_bins = 11;
  config.likelihood_scale = 0.02;
  PhaseTracker tracker(makeReference(), config);
  DenseBelief oracle(*tracker.tables());
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  double t = 0;
  int compared = 0;
  double worst_marginal = 0, worst_hz = 0, worst_confidence = 0;
  for (int f = 0; f < 240; ++f) {
    // Mostly frames 1/30 s apart with a posture; some without one; three gaps of 2–4 frames (coasting);
    // a heel observation every 33 frames, reported one frame late.
    const int steps = f == 0 ? 0 : (f % 57 == 0 ? 2 + f % 3 : 1);
    t += steps / 30.0;
    const bool posture = f % 13 != 5;
    Eigen::Vector3d y = cycle(0.3 + 1.1 * t) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const PhaseObservation heel{0.95, t - 1 / 30.0, 0.015};
    const int observed = f % 33 == 20 ? 1 : 0;
    const PhaseEstimate& e = tracker.update(posture ? y.data() : nullptr, t, std::span<const PhaseObservation>(&heel, observed));
    for (int s = 0; s < steps; ++s) oracle.predict();
    if (posture) oracle.likelihood(y.data());
    if (observed) oracle.observe(heel, t);
    oracle.normalise();
    ASSERT_EQ(e.frames_coasted, std::max(0, steps - 1)) << "frame " << f;
    // Single precision keeps ~7 significant digits; errors must not build up over the frames.
    const Eigen::VectorXd m = oracle.marginal();
    const double c = m.dot(tracker.tables()->cosines()), s = m.dot(tracker.tables()->sines());
    worst_marginal = std::max(worst_marginal, (tracker.phaseMarginal() - m).cwiseAbs().maxCoeff() / m.maxCoeff());
    worst_hz = std::max(worst_hz, std::fabs(e.stride_hz - oracle.strideHz()));
    worst_confidence = std::max(worst_confidence, std::fabs(e.confidence - std::sqrt(c * c + s * s)));
    ++compared;
  }
  EXPECT_EQ(compared, 240);
  EXPECT_LT(worst_marginal, 5e-6);  // relative to the marginal's peak
  EXPECT_LT(worst_hz, 1e-6);
  EXPECT_LT(worst_confidence, 1e-7);
  std::printf("worst relative marginal error %.2e, stride frequency %.2e Hz, confidence %.2e\n", worst_marginal, worst_hz,
              worst_confidence);
  // The walk was followed, not a flat belief (the last frame has no posture: coasting).
  EXPECT_EQ(tracker.estimate().status, TrackingStatus::Coasting);
  EXPECT_GT(tracker.estimate().confidence, 0.9);
}

// A stride is measured between two phase-0 crossings both seen while locked. After tracking is
// (re)acquired (at the start, after confidence was lost coasting without postures, and after a gap
// longer than max_coast_s) the first crossing ends a stride whose start was not seen: it carries
// duration 0, never the time since a crossing before the loss; every completion away from the
// coasting measures one true stride.
TEST(PhaseTracker, AStrideIsMeasuredOnlyBetweenCrossingsSeenWhileLocked) {
  PhaseTracker tracker(makeReference());
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  const double hz = 0.9, start = 0.2;
  std::vector<PhaseTrackerEvent> events;
  for (int f = 0; f < 30 * 30; ++f) {
    const double t = f / 30.0;
    Eigen::Vector3d y = cycle(start + hz * t) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (t >= 20.0 && t < 21.0) continue;  // a gap longer than max_coast_s: the belief starts again
    tracker.update(t >= 10.0 && t < 16.0 ? nullptr : y.data(), t);  // 10-16 s: no posture, coasting until lost
    for (const auto& e : tracker.events()) events.push_back(e);
  }
  int acquisitions = 0, losses = 0, unmeasured = 0, measured = 0;
  bool first_crossing_pending = false;
  for (const auto& e : events) {
    if (e.kind == PhaseTrackerEvent::Kind::TrackingAcquired) {
      ++acquisitions;
      first_crossing_pending = true;
    } else if (e.kind == PhaseTrackerEvent::Kind::TrackingLost) {
      ++losses;
    } else if (e.kind == PhaseTrackerEvent::Kind::StrideCompleted) {
      if (first_crossing_pending) {
        EXPECT_EQ(e.stride_duration_s, 0.0) << "the first crossing after acquisition at " << e.time_s << " s";
        ++unmeasured;
        first_crossing_pending = false;
      } else if (e.time_s >= 10.0 && e.time_s < 16.0 + 1.0 / hz) {
        // Crossings the tracker places coasting before it gives up, and the stride after them:
        // whatever they measure, never the time across the loss.
        EXPECT_LT(e.stride_duration_s, 1.0 / hz + 0.05) << "stride ending at " << e.time_s << " s";
      } else {
        EXPECT_NEAR(e.stride_duration_s, 1.0 / hz, 0.05) << "stride ending at " << e.time_s << " s";
        ++measured;
      }
    }
  }
  ASSERT_GE(losses, 2) << "coasting must lose confidence, and the gap must reset the belief";
  ASSERT_GE(acquisitions, 3);
  EXPECT_EQ(unmeasured, acquisitions);
  EXPECT_GE(measured, 15);
}
}  // namespace ASPACE_TEST_FILE
