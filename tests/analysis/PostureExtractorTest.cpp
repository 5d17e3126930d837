#include "aspace/analysis/PostureExtractor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/SyntheticWalker.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/UpAxisDetector.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;
using aspace::test::SyntheticWalker;

namespace {
Eigen::Matrix3d zUpLab() {  // internal (x, y, z) -> lab with z up: lab = (x, -z, y)
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return m;
}

PostureSequence postures(const SyntheticWalker& w, double rate, int frames, PostureVariant v) {
  MarkerSequence m = w.sequence(rate, frames);
  MarkerSetChoice c = MarkerSetCatalog::choose(m.labels);
  UpAxisDetector up;
  up.compute(m, c.binding);
  PostureExtractor::Options o;
  o.variant = v;
  o.to_internal = up.upAxis().toInternal();
  PostureExtractor e(c.binding, o, rate);
  return e.extractAll(m);
}
}  // namespace

TEST(PostureExtractor, SyntheticWalkerAnglesMatchClosedForm) {
  SyntheticWalker w;
  PostureSequence p = postures(w, 30.0, 60, PostureVariant::FullBody);
  ASSERT_EQ(p.validCount(), 60);
  EXPECT_NEAR(p.leg_length_m, 0.9, 1e-3);  // 0.45 + 0.45 (plus a 0.0045 lateral knee offset)
  for (int f = 0; f < 60; ++f) {
    const double t = f / 30.0;
    // Left thigh elevation relative to the (level) hip limb: -(pi/2 - |thigh|) up to the small
    // lateral knee offset; the thigh's longitude is its forward swing.
    const double thigh = w.thigh(t, false);
    EXPECT_NEAR(p.values(f, 13), -(std::numbers::pi / 2 - std::abs(thigh)), 0.03) << f;
    EXPECT_NEAR(p.values(f, 0), (1.0 + 0.02 * std::cos(2 * w.omega() * t)) / p.leg_length_m, 1e-9);
  }
}

TEST(PostureExtractor, InvariantToWalkingDirectionTranslationAndUpAxis) {
  SyntheticWalker a;
  PostureSequence pa = postures(a, 60.0, 120, PostureVariant::FullBody);
  SyntheticWalker b = a;
  b.yaw = 2.1;  // walking in another direction
  b.offset = Eigen::Vector3d(3.0, -7.5, 0.0);  // horizontal in the Z-up lab
  b.to_lab = zUpLab();
  PostureSequence pb = postures(b, 60.0, 120, PostureVariant::FullBody);
  ASSERT_EQ(pa.validCount(), 120);
  ASSERT_EQ(pb.validCount(), 120);
  EXPECT_LT((pa.values - pb.values).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PostureExtractor, OnlinePathMatchesOfflineOnSteadyWalkAndAllocatesNoState) {
  SyntheticWalker w;
  w.yaw = -0.7;
  MarkerSequence m = w.sequence(30.0, 150);
  MarkerSetChoice c = MarkerSetCatalog::choose(m.labels);
  PostureExtractor::Options o;
  o.leg_length_m = 0.9;
  PostureExtractor online(c.binding, o, 30.0);
  PostureSequence offline = PostureExtractor(c.binding, o, 30.0).extractAll(m);
  double x[37];
  double worst = 0.0;
  for (int f = 0; f < 150; ++f) {
    ASSERT_TRUE(online.extract(m.positions.row(f).data(), x));
    if (f < 60) continue;  // the causal velocity filter (time constant 1 s) must settle first
    for (int i = 0; i < 37; ++i) worst = std::max(worst, std::abs(x[i] - offline.values(f, i)));
  }
  // The two headings differ only by the smoothing of the pelvis' lateral sway.
  EXPECT_LT(worst, 0.025) << "measured worst difference";
}

TEST(PostureExtractor, MissingJointMarksFrameInvalid) {
  SyntheticWalker w;
  MarkerSequence m = w.sequence(30.0, 10);
  m.setMissing(4, m.indexOf("lradius"));
  MarkerSetChoice c = MarkerSetCatalog::choose(m.labels);
  PostureExtractor full(c.binding, {}, 30.0);
  PostureSequence p = full.extractAll(m);
  EXPECT_EQ(p.validCount(), 9);
  EXPECT_EQ(p.valid[4], 0);
  EXPECT_TRUE(p.values.row(4).array().isNaN().all());
  PostureExtractor::Options lower;
  lower.variant = PostureVariant::LowerBody;
  EXPECT_EQ(PostureExtractor(c.binding, lower, 30.0).extractAll(m).validCount(), 10);
}

TEST(UpAxisDetector, FindsZUpAndYUp) {
  SyntheticWalker w;
  MarkerSequence y = w.sequence(30.0, 30);
  MarkerSetChoice c = MarkerSetCatalog::choose(y.labels);
  UpAxisDetector d;
  ASSERT_EQ(d.compute(y, c.binding).info(), UpAxisDetector::Status::Success);
  EXPECT_EQ(d.upAxis().letter(), 'y');
  EXPECT_EQ(d.upAxis().sign, 1);
  w.to_lab = zUpLab();
  d.compute(w.sequence(30.0, 30), c.binding);
  EXPECT_EQ(d.upAxis().letter(), 'z');
  EXPECT_EQ(d.upAxis().sign, 1);
  EXPECT_GT(d.confidence(), 0.95);
  // The rotation takes the lab's up to +Y and is proper.
  const Eigen::Matrix3d r = d.upAxis().toInternal();
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
  EXPECT_TRUE((r * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      UpAxis u{axis, sign};
      Eigen::Vector3d up = Eigen::Vector3d::Zero();
      up(axis) = sign;
      EXPECT_TRUE((u.toInternal() * up).isApprox(Eigen::Vector3d::UnitY())) << axis << sign;
      EXPECT_NEAR(u.toInternal().determinant(), 1.0, 1e-15);
    }
}
}  // namespace ASPACE_TEST_FILE
