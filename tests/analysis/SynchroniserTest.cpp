#include "aspace/analysis/Synchroniser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numeric>

#include "analysis/SyntheticGait.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/CurveBand.h"
#include "aspace/analysis/DtwAligner.h"
#include "aspace/analysis/LinearTimeNormaliser.h"
#include "aspace/analysis/StrideManifold.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;
using aspace::testing::SyntheticGait;

namespace {
double cyclicGap(double a, double b) {
  double g = std::abs(a - b);
  g -= std::floor(g);
  return std::min(g, 1.0 - g);
}
/// p with SyntheticGait::warp(p, eps) = tau (bisection; the warp is monotone).
double inverseWarp(double tau, double eps) {
  double lo = -0.5, hi = 1.5;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (SyntheticGait::warp(mid, eps) < tau ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) - std::floor(0.5 * (lo + hi));
}
StrideManifold manifoldOf(const ASpace& a, const Stride& s) {
  StrideManifold g;
  g.compute(a.projectRows(s.postures), s.valid);
  return g;
}
}  // namespace

TEST(Synchroniser, RecoversAKnownWarp) {
  SyntheticGait gait;
  // Reference trained on unwarped strides: its key-frames sit at the true cycle phases τ_k.
  std::vector<Stride> straight;
  for (int i = 0; i < 6; ++i) straight.push_back(gait.stride(1.0 + 0.04 * i, 0.0, 1e-4, 20 + i));
  ActionModelTrainer trainer;
  trainer.compute(straight);
  ASSERT_EQ(trainer.info(), ActionModelTrainer::Status::Ok) << trainer.message();
  const ActionModel& model = trainer.model();
  const ASpace a = model.aspace();
  Synchroniser sync(model.synchronisationReference());
  const int K = model.keyFrameCount();
  Eigen::MatrixXd unwarpedSamples;
  for (double eps : {0.0, 0.45, -0.45}) {
    const Stride s = gait.stride(1.13, eps, 0.0, 5);
    const StrideManifold g = manifoldOf(a, s);
    ASSERT_EQ(sync.compute(g.spline()).info(), Synchroniser::Status::Ok);
    for (int k = 0; k < K; ++k) {
      const double expected = inverseWarp(model.keyFrames[k].p, eps);
      EXPECT_LT(cyclicGap(sync.keyFramePhases()(k), expected), 0.006) << "eps " << eps << " k " << k;
      // The warp maps each key-frame onto its reference arc position.
      EXPECT_LT(cyclicGap(sync.warp(sync.keyFramePhases()(k)), model.keyFrames[k].arc), 1e-9);
    }
    // The warp is monotone (cyclically: one wrap over the cycle).
    const Eigen::VectorXd w = sync.frameWarp(s.frameCount());
    int wraps = 0;
    for (int f = 1; f + 1 < s.frameCount(); ++f) wraps += w(f) < w(f - 1) ? 1 : 0;
    EXPECT_LE(wraps, 1);
    // Speed/timing independence: the synchronised curve is the same whatever the warp.
    if (eps == 0.0) unwarpedSamples = sync.samples();
    else EXPECT_LT((sync.samples() - unwarpedSamples).cwiseAbs().maxCoeff(), 0.02 * unwarpedSamples.cwiseAbs().maxCoeff());
  }
}

TEST(Synchroniser, SamplesAreUniformInOwnArcWithinSegments) {
  SyntheticGait gait;
  ActionModelTrainer trainer;
  trainer.compute(gait.strides(12));
  ASSERT_EQ(trainer.info(), ActionModelTrainer::Status::Ok);
  const ActionModel& model = trainer.model();
  Synchroniser sync(model.synchronisationReference(), {0, 400});
  const StrideManifold g = manifoldOf(model.aspace(), gait.stride(1.2, 0.3, 0.0, 9));
  ASSERT_EQ(sync.compute(g.spline()).info(), Synchroniser::Status::Ok);
  // Inside one key-frame segment, consecutive synchronised samples are equally spaced in arc.
  const auto& arcs = model.synchronisationReference().arcs;
  const int i0 = static_cast<int>(std::ceil(arcs(1) * 400)) + 1, i1 = static_cast<int>(std::floor(arcs(2) * 400)) - 1;
  ASSERT_GT(i1 - i0, 10);
  std::vector<double> steps;
  for (int i = i0 + 1; i <= i1; ++i) steps.push_back((sync.samples().row(i) - sync.samples().row(i - 1)).norm());
  const double mean = std::accumulate(steps.begin(), steps.end(), 0.0) / steps.size();
  for (double st : steps) EXPECT_NEAR(st / mean, 1.0, 0.01);
}

TEST(Synchroniser, ReportsFailures) {
  SyntheticGait gait;
  ActionModelTrainer trainer;
  trainer.compute(gait.strides(6));
  ASSERT_EQ(trainer.info(), ActionModelTrainer::Status::Ok);
  auto ref = trainer.model().synchronisationReference();
  const StrideManifold g = manifoldOf(trainer.model().aspace(), gait.stride(1.1, 0.0, 0.0));
  Synchroniser bad(ref);
  EXPECT_TRUE(std::isnan(bad.warp(0.3)));  // not computed: no silent numbers
  auto broken = ref;
  broken.arcs(1) = broken.arcs(0);
  EXPECT_EQ(Synchroniser(broken).compute(g.spline()).info(), Synchroniser::Status::InvalidReference);
  auto narrow = ref;
  narrow.keyFrames.conservativeResize(Eigen::NoChange, ref.keyFrames.cols() - 1);
  narrow.weights.conservativeResize(ref.weights.size() - 1);
  EXPECT_EQ(Synchroniser(narrow).compute(g.spline()).info(), Synchroniser::Status::DimensionMismatch);
  EXPECT_EQ(Synchroniser(ref, {6, 100}).compute(g.spline()).info(), Synchroniser::Status::NoCorrespondence);
  EXPECT_EQ(Synchroniser(ref).compute(CubicSpline()).info(), Synchroniser::Status::InvalidCurve);
}

TEST(Baselines, LinearNormaliserHas101InclusiveSamples) {
  SyntheticGait gait;
  const Stride s = gait.stride(1.1, 0.0, 0.0);
  LinearTimeNormaliser lin;
  ASSERT_EQ(lin.compute(s.postures, s.valid).info(), LinearTimeNormaliser::Status::Ok);
  ASSERT_EQ(lin.samples().rows(), 101);
  EXPECT_LT((lin.samples().row(0) - s.postures.row(0)).norm(), 1e-14);
  EXPECT_LT((lin.samples().row(100) - s.postures.row(s.frameCount() - 1)).norm(), 1e-14);
  EXPECT_LT((lin.samples().row(50).transpose() - gait.posture(0.5)).norm(), 1e-3);
  EXPECT_DOUBLE_EQ(LinearTimeNormaliser::warp(10, 34), 10.0 / 33.0);
  Stride gappy = s;
  gappy.valid(0) = false;
  EXPECT_EQ(lin.compute(gappy.postures, gappy.valid).info(), LinearTimeNormaliser::Status::EndpointInvalid);
}

TEST(Baselines, DtwRecoversAShiftedSequence) {
  // Query = reference delayed by a monotone warp; DTW must map it back.
  const int R = 101;
  Eigen::MatrixXd ref(R, 2), query(R, 2);
  for (int i = 0; i < R; ++i) {
    const double p = i / 100.0, tau = SyntheticGait::warp(p, 0.3);
    ref.row(i) << std::sin(2 * M_PI * p), std::cos(4 * M_PI * p);
    query.row(i) << std::sin(2 * M_PI * tau), std::cos(4 * M_PI * tau);
  }
  DtwAligner dtw({0.15});
  ASSERT_EQ(dtw.compute(ref, query).info(), DtwAligner::Status::Ok);
  EXPECT_EQ(dtw.path().front(), std::make_pair(0, 0));
  EXPECT_EQ(dtw.path().back(), std::make_pair(R - 1, R - 1));
  for (size_t i = 1; i < dtw.path().size(); ++i) {
    EXPECT_GE(dtw.path()[i].first, dtw.path()[i - 1].first);
    EXPECT_GE(dtw.path()[i].second, dtw.path()[i - 1].second);
  }
  for (int q = 0; q < R; ++q) EXPECT_NEAR(dtw.warp()(q), SyntheticGait::warp(q / 100.0, 0.3), 0.02);
  EXPECT_LT((dtw.aligned() - ref).cwiseAbs().maxCoeff(), 0.1);
  // A band too narrow for the warp leaves a larger residual than a wide one.
  DtwAligner narrow({0.01});
  narrow.compute(ref, query);
  EXPECT_GT(narrow.distance(), dtw.distance());
  EXPECT_EQ(dtw.compute(ref, query.leftCols(1)).info(), DtwAligner::Status::DimensionMismatch);
}

TEST(Baselines, ResidualPhaseVarianceByAlignmentMethod) {
  // Strides with strongly varying timing (eps in ±0.45): key-frame synchronisation and DTW must
  // remove more of the timing variance than linear normalisation.
  SyntheticGait gait;
  std::vector<Stride> strides;
  for (int i = 0; i < 16; ++i) strides.push_back(gait.stride(0.9 + 0.03 * i, 0.45 * std::sin(2.1 * i), 1e-3, 40 + i));
  ActionModelTrainer trainer;
  trainer.compute(strides);
  ASSERT_EQ(trainer.info(), ActionModelTrainer::Status::Ok);
  const ActionModel& model = trainer.model();
  const ASpace a = model.aspace();
  std::vector<Eigen::MatrixXd> linear, dtw, synced;
  LinearTimeNormaliser lin;
  for (const Stride& s : strides) {
    lin.compute(a.projectRows(s.postures));
    linear.push_back(lin.samples());
  }
  CurveBand linearBand;
  linearBand.compute(linear);
  DtwAligner aligner({0.2});
  for (const auto& c : linear) {
    aligner.compute(linearBand.mean(), c, a.inverseEigenvalues());
    dtw.push_back(aligner.aligned());
  }
  Synchroniser sync(model.synchronisationReference());
  for (const Stride& s : strides) {
    ASSERT_EQ(sync.compute(manifoldOf(a, s).spline()).info(), Synchroniser::Status::Ok);
    synced.push_back(sync.samples());
  }
  CurveBand dtwBand, syncBand;
  dtwBand.compute(dtw);
  syncBand.compute(synced);
  std::cout << "residual phase variance (aSpace units): linear " << linearBand.residualVariance()
            << " dtw " << dtwBand.residualVariance() << " key-frame " << syncBand.residualVariance() << "\n";
  EXPECT_LT(syncBand.residualVariance(), 0.25 * linearBand.residualVariance());
  EXPECT_LT(dtwBand.residualVariance(), 0.5 * linearBand.residualVariance());
}
}  // namespace ASPACE_TEST_FILE
