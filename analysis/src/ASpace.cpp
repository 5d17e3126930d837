#include "aspace/analysis/ASpace.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace aspace::analysis {
namespace {
constexpr Eigen::Index kBlockRows = 4096;  // rows per rank update: bounded scratch, O(N) time

bool rowUsed(const ASpace::ValidFlags* valid, Eigen::Index r) {
  return valid == nullptr || valid->size() == 0 || (*valid)(r);
}
}  // namespace

ASpace& ASpace::compute(const Eigen::MatrixXd& postures, const ValidFlags& valid, double threshold) {
  return compute(std::vector<const Eigen::MatrixXd*>{&postures},
                 std::vector<const ValidFlags*>{&valid}, threshold);
}

ASpace& ASpace::compute(const std::vector<const Eigen::MatrixXd*>& blocks,
                        const std::vector<const ValidFlags*>& valid, double threshold) {
  *this = ASpace();
  threshold_ = threshold;
  if (!(threshold > 0.0 && threshold <= 1.0)) {
    status_ = Status::InvalidThreshold;
    return *this;
  }
  if (blocks.empty() || blocks.front()->cols() == 0) {
    status_ = Status::TooFewPostures;
    return *this;
  }
  const Eigen::Index n = blocks.front()->cols();
  // Two passes (mean, then centred scatter): numerically safer than raw sums of squares.
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  long long count = 0;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Eigen::MatrixXd& X = *blocks[b];
    const ValidFlags* v = b < valid.size() ? valid[b] : nullptr;
    if (X.cols() != n || (v && v->size() != 0 && v->size() != X.rows())) {
      status_ = Status::ShapeMismatch;
      return *this;
    }
    for (Eigen::Index r = 0; r < X.rows(); ++r) {
      if (!rowUsed(v, r)) continue;
      if (!X.row(r).allFinite()) {
        status_ = Status::NonFinite;
        return *this;
      }
      sum += X.row(r).transpose();
      ++count;
    }
  }
  if (count < 2) {
    status_ = Status::TooFewPostures;
    return *this;
  }
  mean_ = sum / static_cast<double>(count);
  Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd block(kBlockRows, n);
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Eigen::MatrixXd& X = *blocks[b];
    const ValidFlags* v = b < valid.size() ? valid[b] : nullptr;
    Eigen::Index filled = 0;
    for (Eigen::Index r = 0; r < X.rows(); ++r) {
      if (!rowUsed(v, r)) continue;
      block.row(filled++) = X.row(r) - mean_.transpose();
      if (filled == kBlockRows) {
        scatter.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
        filled = 0;
      }
    }
    if (filled > 0)
      scatter.selfadjointView<Eigen::Lower>().rankUpdate(block.topRows(filled).transpose());
  }
  scatter = scatter.selfadjointView<Eigen::Lower>();
  finish(scatter, count, threshold);
  return *this;
}

void ASpace::finish(const Eigen::MatrixXd& scatter, long long count, double threshold) {
  const Eigen::Index n = scatter.rows();
  const Eigen::MatrixXd covariance = scatter / static_cast<double>(count - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
  if (solver.info() != Eigen::Success) {
    status_ = Status::NonFinite;
    return;
  }
  // Eigen returns ascending eigenvalues: reverse to descending.
  eigenvalues_ = solver.eigenvalues().reverse();
  eigenvectors_ = solver.eigenvectors().rowwise().reverse();
  // Tiny negative values are round-off of a positive semi-definite matrix.
  eigenvalues_ = eigenvalues_.cwiseMax(0.0);
  // Fix each eigenvector's sign (largest-magnitude component positive) so models are reproducible.
  for (Eigen::Index c = 0; c < n; ++c) {
    Eigen::Index arg;
    eigenvectors_.col(c).cwiseAbs().maxCoeff(&arg);
    if (eigenvectors_(arg, c) < 0) eigenvectors_.col(c) *= -1.0;
  }
  const double total = eigenvalues_.sum();
  count_ = count;
  threshold_ = threshold;
  if (!(total > 0.0)) {
    status_ = Status::TooFewPostures;  // all postures identical: no variance to model
    return;
  }
  double cumulative = 0.0;
  m_ = static_cast<int>(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    cumulative += eigenvalues_(k);
    if (cumulative / total >= threshold * (1.0 - 1e-12)) {
      m_ = static_cast<int>(k + 1);
      break;
    }
  }
  // A component with zero variance cannot be whitened.
  while (m_ > 1 && !(eigenvalues_(m_ - 1) > 0.0)) --m_;
  status_ = Status::Ok;
}

ASpace ASpace::fromParts(const Eigen::VectorXd& mean, const Eigen::MatrixXd& eigenvectors,
                         const Eigen::VectorXd& eigenvalues, int m, double threshold,
                         long long postureCount) {
  ASpace a;
  a.mean_ = mean;
  a.eigenvectors_ = eigenvectors;
  a.eigenvalues_ = eigenvalues;
  a.m_ = m;
  a.threshold_ = threshold;
  a.count_ = postureCount;
  const Eigen::Index n = mean.size();
  const bool shapesOk = n > 0 && eigenvectors.rows() == n && eigenvectors.cols() == n &&
                        eigenvalues.size() == n && m >= 1 && m <= n;
  a.status_ = !shapesOk ? Status::TooFewPostures
              : (!mean.allFinite() || !eigenvectors.allFinite() || !eigenvalues.allFinite() ||
                 !(eigenvalues.head(m).minCoeff() > 0.0))
                  ? Status::NonFinite
                  : Status::Ok;
  return a;
}

double ASpace::explainedVariance() const {
  const double total = eigenvalues_.sum();
  return total > 0.0 ? eigenvalues_.head(m_).sum() / total : 0.0;
}

Eigen::VectorXd ASpace::project(const Eigen::VectorXd& x) const {
  return eigenvectors_.leftCols(m_).transpose() * (x - mean_);
}

Eigen::MatrixXd ASpace::projectRows(const Eigen::MatrixXd& X) const {
  return (X.rowwise() - mean_.transpose()) * eigenvectors_.leftCols(m_);
}

Eigen::VectorXd ASpace::backProject(const Eigen::VectorXd& y) const {
  return mean_ + eigenvectors_.leftCols(m_) * y;
}

Eigen::MatrixXd ASpace::backProjectRows(const Eigen::MatrixXd& Y) const {
  return (Y * eigenvectors_.leftCols(m_).transpose()).rowwise() + mean_.transpose();
}

double ASpace::whitenedDistance(const Eigen::VectorXd& y) const {
  return (y.array().square() / eigenvalues_.head(m_).array()).sum();
}

Eigen::VectorXd ASpace::inverseEigenvalues() const {
  return eigenvalues_.head(m_).cwiseInverse();
}

}  // namespace aspace::analysis
