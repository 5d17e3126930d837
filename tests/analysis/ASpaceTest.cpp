#include "aspace/analysis/ASpace.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <random>

#include "analysis/SyntheticGait.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::analysis::ASpace;

namespace {
Eigen::MatrixXd pooled(int strides) {
  aspace::testing::SyntheticGait gait;
  auto all = gait.strides(strides);
  Eigen::Index rows = 0;
  for (auto& s : all) rows += s.frameCount();
  Eigen::MatrixXd X(rows, gait.n);
  Eigen::Index r = 0;
  for (auto& s : all) { X.middleRows(r, s.frameCount()) = s.postures; r += s.frameCount(); }
  return X;
}
}  // namespace

TEST(ASpace, EigenvectorsOrthonormalAndEigenvaluesDescending) {
  const Eigen::MatrixXd X = pooled(20);
  ASpace a;
  a.compute(X);
  ASSERT_EQ(a.info(), ASpace::Status::Ok);
  const Eigen::MatrixXd& E = a.eigenvectors();
  EXPECT_LT((E.transpose() * E - Eigen::MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff(), 1e-12);
  for (int k = 1; k < 16; ++k) EXPECT_GE(a.eigenvalues()(k - 1), a.eigenvalues()(k));
  // Rank-6 signal plus 1e-3 noise: six components carry >= 95 % of the variance.
  EXPECT_LE(a.m(), 6);
  EXPECT_GE(a.explainedVariance(), 0.95);
  // Mean and covariance against a direct computation.
  const Eigen::VectorXd mean = X.colwise().mean();
  EXPECT_LT((a.mean() - mean).cwiseAbs().maxCoeff(), 1e-14);
  const Eigen::MatrixXd C = (X.rowwise() - mean.transpose()).transpose() * (X.rowwise() - mean.transpose()) / (X.rows() - 1.0);
  const Eigen::MatrixXd rebuilt = E * a.eigenvalues().asDiagonal() * E.transpose();
  EXPECT_LT((rebuilt - C).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(ASpace, ReconstructionErrorEqualsDiscardedVariance) {
  const Eigen::MatrixXd X = pooled(20);
  ASpace a;
  a.compute(X, {}, 0.95);
  ASSERT_EQ(a.info(), ASpace::Status::Ok);
  const Eigen::MatrixXd Xhat = a.backProjectRows(a.projectRows(X));
  const double meanSquaredError = (X - Xhat).squaredNorm() / (X.rows() - 1.0);
  const double discarded = a.eigenvalues().tail(16 - a.m()).sum();
  EXPECT_NEAR(meanSquaredError, discarded, 1e-12 * (1.0 + discarded));
  // Single-posture API agrees with the row API.
  EXPECT_LT((a.project(X.row(5).transpose()) - a.projectRows(X.row(5)).transpose()).norm(), 1e-14);
}

TEST(ASpace, WhitenedDistanceIsMahalanobisOfProjection) {
  const Eigen::MatrixXd X = pooled(10);
  ASpace a;
  a.compute(X, {}, 1.0);
  ASSERT_EQ(a.m(), 16);
  const Eigen::VectorXd x = X.row(3).transpose();
  const Eigen::MatrixXd C = a.eigenvectors() * a.eigenvalues().asDiagonal() * a.eigenvectors().transpose();
  const double mahalanobis = (x - a.mean()).transpose() * C.inverse() * (x - a.mean());
  EXPECT_NEAR(a.whitenedDistance(a.project(x)), mahalanobis, 1e-6 * mahalanobis);
}

TEST(ASpace, InvalidRowsAreSkippedAndBadInputReported) {
  Eigen::MatrixXd X = pooled(5);
  ASpace::ValidFlags valid = ASpace::ValidFlags::Constant(X.rows(), true);
  X.row(4).setConstant(std::nan(""));
  valid(4) = false;
  ASpace a;
  EXPECT_EQ(a.compute(X, valid).info(), ASpace::Status::Ok);
  EXPECT_EQ(a.postureCount(), X.rows() - 1);
  EXPECT_EQ(a.compute(X).info(), ASpace::Status::NonFinite);
  EXPECT_EQ(a.compute(X.topRows(1)).info(), ASpace::Status::TooFewPostures);
  EXPECT_EQ(a.compute(X, valid.head(3)).info(), ASpace::Status::ShapeMismatch);
  EXPECT_EQ(a.compute(X, valid, 1.5).info(), ASpace::Status::InvalidThreshold);
}
}  // namespace ASPACE_TEST_FILE
