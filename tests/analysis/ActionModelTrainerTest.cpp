#include "aspace/analysis/ActionModelTrainer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/SyntheticGait.h"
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
ActionModel train(const std::vector<Stride>& strides) {
  ActionModelTrainer trainer;
  trainer.compute(strides);
  EXPECT_EQ(trainer.info(), ActionModelTrainer::Status::Ok) << trainer.message();
  return trainer.model();
}
/// Resamples a stride to a new duration (cubic interpolation over its own frames), as if the
/// same walk were played faster or slower.
Stride playAt(const Stride& s, double speed) {
  StrideManifold g;
  g.compute(s.postures);
  const int F = static_cast<int>(std::lround((s.frameCount() - 1) / speed)) + 1;
  Stride out;
  out.source = s.source;
  out.postures.resize(F, s.postures.cols());
  for (int f = 0; f < F; ++f) out.postures.row(f) = g.spline()(f / double(F - 1)).transpose();
  return out;
}
}  // namespace

TEST(ActionModelTrainer, TrainsOnSyntheticGait) {
  SyntheticGait gait;
  const ActionModel model = train(gait.strides(24));
  EXPECT_EQ(model.stridesUsed, 24);
  EXPECT_EQ(model.dimension(), 16);
  EXPECT_LE(model.m, 6);
  EXPECT_GE(model.keyFrameCount(), 3);
  EXPECT_EQ(model.meanManifold.rows(), 200);
  EXPECT_EQ(model.keyFrames[0].arc, 0.0);
  for (int k = 1; k < model.keyFrameCount(); ++k) {
    EXPECT_GT(model.keyFrames[k].p, model.keyFrames[k - 1].p);
    EXPECT_GT(model.keyFrames[k].arc, model.keyFrames[k - 1].arc);
  }
  // Key-frames are local maxima of the profile: d at a key-frame beats its neighbours 2 % of p away.
  const ASpace a = model.aspace();
  for (const auto& kf : model.keyFrames) {
    const int i = static_cast<int>(std::lround(kf.p * 200)) % 200;
    EXPECT_GE(model.mahalanobisProfile(i) + 1e-9, model.mahalanobisProfile((i + 4) % 200));
    EXPECT_GE(model.mahalanobisProfile(i) + 1e-9, model.mahalanobisProfile((i + 196) % 200));
    EXPECT_NEAR(a.whitenedDistance(kf.coords), model.mahalanobisProfile(i), 0.05 * model.mahalanobisProfile(i));
  }
  // The training strides' key-frames sit near the mean manifold's (their warps average out).
  for (const auto& kf : model.keyFrames) EXPECT_LT(cyclicGap(kf.gaitCyclePercent / 100.0, kf.p), 0.03);
}

// Options::dropKeyFrames (the presence rule's output): the others keep their phases, are renumbered
// 0, 1, ..., and the p-action runs through them only; an index past the detected ones is refused.
TEST(ActionModelTrainer, DroppedKeyFramesLeaveThePAction) {
  SyntheticGait gait;
  const auto strides = gait.strides(24);
  ActionModelTrainer all;
  all.compute(strides);
  ASSERT_EQ(all.info(), ActionModelTrainer::Status::Ok) << all.message();
  const ActionModel& full = all.model();
  ASSERT_GE(full.keyFrameCount(), 4) << "the synthetic gait needs a key-frame to spare";
  EXPECT_EQ(all.detectedKeyFrames().size(), static_cast<std::size_t>(full.keyFrameCount()));
  ActionModelTrainer::Options o;
  o.dropKeyFrames = {1};
  ActionModelTrainer without(o);
  without.compute(strides);
  ASSERT_EQ(without.info(), ActionModelTrainer::Status::Ok) << without.message();
  const ActionModel& m = without.model();
  EXPECT_EQ(without.detectedKeyFrames().size(), all.detectedKeyFrames().size());
  ASSERT_EQ(m.keyFrameCount(), full.keyFrameCount() - 1);
  EXPECT_EQ(m.m, full.m);
  EXPECT_EQ(m.keyFrames[0].p, full.keyFrames[0].p);
  for (int k = 1; k < m.keyFrameCount(); ++k) {
    EXPECT_EQ(m.keyFrames[k].p, full.keyFrames[k + 1].p) << k;  // renumbered, same phase
    EXPECT_EQ(m.keyFrames[k].coords, full.keyFrames[k + 1].coords) << k;
    EXPECT_GT(m.keyFrames[k].arc, m.keyFrames[k - 1].arc);
  }
  EXPECT_EQ(m.pActionControlPoints().rows(), full.keyFrameCount() - 1);
  o.dropKeyFrames = {full.keyFrameCount()};
  ActionModelTrainer bad(o);
  bad.compute(strides);
  EXPECT_EQ(bad.info(), ActionModelTrainer::Status::KeyFramesFailed);
  EXPECT_NE(bad.message().find("to drop"), std::string::npos) << bad.message();
  o.dropKeyFrames.clear();
  for (int k = 0; k + 2 < full.keyFrameCount(); ++k) o.dropKeyFrames.push_back(k);  // 2 left: no closed p-action
  ActionModelTrainer tooFew(o);
  tooFew.compute(strides);
  EXPECT_EQ(tooFew.info(), ActionModelTrainer::Status::KeyFramesFailed);
  EXPECT_NE(tooFew.message().find("expected at least 3"), std::string::npos) << tooFew.message();
}

TEST(ActionModelTrainer, KeyFramesInvariantToPlaybackSpeed) {
  SyntheticGait gait;
  const auto base = gait.strides(20);
  const ActionModel ref = train(base);
  for (double speed : {0.8, 1.2}) {
    std::vector<Stride> changed;
    for (const Stride& s : base) changed.push_back(playAt(s, speed));
    const ActionModel other = train(changed);
    ASSERT_EQ(other.keyFrameCount(), ref.keyFrameCount()) << "speed " << speed;
    for (int k = 0; k < ref.keyFrameCount(); ++k) {
      // Tolerance 0.005 of the cycle (1 sample of the 200-sample mean manifold).
      EXPECT_LT(cyclicGap(other.keyFrames[k].p, ref.keyFrames[k].p), 0.005) << "speed " << speed << " k " << k;
      EXPECT_NEAR(other.keyFrames[k].arc, ref.keyFrames[k].arc, 0.005);
    }
  }
}

TEST(ActionModelTrainer, KeyFramesInvariantToTrainingOrder) {
  SyntheticGait gait;
  auto strides = gait.strides(20);
  const ActionModel ref = train(strides);
  std::mt19937 rng(11);
  std::shuffle(strides.begin(), strides.end(), rng);
  const ActionModel shuffled = train(strides);
  ASSERT_EQ(shuffled.keyFrameCount(), ref.keyFrameCount());
  for (int k = 0; k < ref.keyFrameCount(); ++k) {
    EXPECT_NEAR(shuffled.keyFrames[k].p, ref.keyFrames[k].p, 1e-9);
    EXPECT_NEAR(shuffled.keyFrames[k].arc, ref.keyFrames[k].arc, 1e-9);
  }
  EXPECT_LT((shuffled.mean - ref.mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((shuffled.eigenvalues - ref.eigenvalues).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ActionModelTrainer, ClearFailuresAndSkippedStrides) {
  SyntheticGait gait;
  auto strides = gait.strides(3);
  strides[1].valid.setConstant(false);
  strides[1].source = "bad_file.c3d";
  ActionModelTrainer trainer;
  trainer.compute(strides);
  ASSERT_EQ(trainer.info(), ActionModelTrainer::Status::Ok) << trainer.message();
  ASSERT_EQ(trainer.model().skipped.size(), 1u);
  EXPECT_EQ(trainer.model().skipped[0].source, "bad_file.c3d");
  EXPECT_EQ(trainer.model().skipped[0].reason, "0 valid frames, expected at least 6");
  EXPECT_EQ(trainer.model().stridesUsed, 2);

  trainer.compute({strides[0]});
  EXPECT_EQ(trainer.info(), ActionModelTrainer::Status::TooFewStrides);
  EXPECT_EQ(trainer.message(), "1 usable stride, expected at least 2");
  trainer.compute({strides[1]});
  EXPECT_EQ(trainer.info(), ActionModelTrainer::Status::NoUsableStride);
  EXPECT_EQ(trainer.message(), "no usable stride among 1 (first skipped: bad_file.c3d: 0 valid frames, expected at least 6)");
  trainer.compute({});
  EXPECT_EQ(trainer.info(), ActionModelTrainer::Status::NoUsableStride);

  Stride narrow = strides[0];
  narrow.postures.conservativeResize(Eigen::NoChange, 15);
  trainer.compute({strides[0], strides[2], narrow});
  ASSERT_EQ(trainer.info(), ActionModelTrainer::Status::Ok);
  EXPECT_EQ(trainer.model().skipped[0].reason, "posture dimension 15, expected 16");
}

TEST(ActionModelTrainer, InvalidInteriorFramesAreSkippedNotUsed) {
  SyntheticGait gait;
  auto strides = gait.strides(10);
  // Corrupt some interior frames and flag them invalid: the model must not change much.
  const ActionModel clean = train(strides);
  for (auto& s : strides) {
    s.postures.row(7).setConstant(std::nan(""));
    s.valid(7) = false;
  }
  const ActionModel gappy = train(strides);
  ASSERT_EQ(gappy.keyFrameCount(), clean.keyFrameCount());
  for (int k = 0; k < clean.keyFrameCount(); ++k)
    EXPECT_LT(cyclicGap(gappy.keyFrames[k].p, clean.keyFrames[k].p), 0.01);
}
}  // namespace ASPACE_TEST_FILE
