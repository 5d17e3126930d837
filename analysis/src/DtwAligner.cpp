#include "aspace/analysis/DtwAligner.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aspace::analysis {

DtwAligner& DtwAligner::compute(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& query,
                                const Eigen::VectorXd& weights) {
  path_.clear();
  warp_.resize(0);
  aligned_.resize(0, 0);
  const int R = static_cast<int>(reference.rows()), Q = static_cast<int>(query.rows());
  const Eigen::Index d = reference.cols();
  if (R == 0 || Q == 0 || d == 0) {
    status_ = Status::EmptyInput;
    return *this;
  }
  if (query.cols() != d || (weights.size() != 0 && weights.size() != d)) {
    status_ = Status::DimensionMismatch;
    return *this;
  }
  if (!reference.allFinite() || !query.allFinite()) {
    status_ = Status::NonFinite;
    return *this;
  }
  const Eigen::VectorXd w = weights.size() ? weights : Eigen::VectorXd::Ones(d);
  // Band around the scaled diagonal q ≈ r (Q − 1) / (R − 1); wide enough to hold a path.
  const double halfWidth = std::max(1.0, std::ceil(options_.band * std::max(R, Q)));
  const double slope = R > 1 ? double(Q - 1) / (R - 1) : 0.0;
  auto inBand = [&](int r, int q) { return std::abs(q - r * slope) <= halfWidth + 1e-9; };
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd D = Eigen::MatrixXd::Constant(R, Q, inf);
  for (int r = 0; r < R; ++r)
    for (int q = 0; q < Q; ++q) {
      if (!inBand(r, q)) continue;
      const double c = ((reference.row(r) - query.row(q)).array().square() * w.transpose().array()).sum();
      double prev = (r == 0 && q == 0) ? 0.0 : inf;
      if (r > 0) prev = std::min(prev, D(r - 1, q));
      if (q > 0) prev = std::min(prev, D(r, q - 1));
      if (r > 0 && q > 0) prev = std::min(prev, D(r - 1, q - 1));
      D(r, q) = c + prev;
    }
  distance_ = D(R - 1, Q - 1);
  // Backtrack (prefer the diagonal on ties).
  int r = R - 1, q = Q - 1;
  path_.push_back({r, q});
  while (r > 0 || q > 0) {
    const double diag = (r > 0 && q > 0) ? D(r - 1, q - 1) : inf;
    const double up = r > 0 ? D(r - 1, q) : inf;
    const double left = q > 0 ? D(r, q - 1) : inf;
    if (diag <= up && diag <= left) { --r; --q; }
    else if (up <= left) { --r; }
    else { --q; }
    path_.push_back({r, q});
  }
  std::reverse(path_.begin(), path_.end());
  warp_ = Eigen::VectorXd::Zero(Q);
  Eigen::VectorXd warpCount = Eigen::VectorXd::Zero(Q);
  aligned_ = Eigen::MatrixXd::Zero(R, d);
  Eigen::VectorXd alignedCount = Eigen::VectorXd::Zero(R);
  for (const auto& [pr, pq] : path_) {
    warp_(pq) += R > 1 ? double(pr) / (R - 1) : 0.0;
    warpCount(pq) += 1.0;
    aligned_.row(pr) += query.row(pq);
    alignedCount(pr) += 1.0;
  }
  warp_ = warp_.cwiseQuotient(warpCount);
  aligned_ = alignedCount.cwiseInverse().asDiagonal() * aligned_;
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
