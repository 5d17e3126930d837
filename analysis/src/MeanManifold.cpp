#include "aspace/analysis/MeanManifold.h"

namespace aspace::analysis {

MeanManifold& MeanManifold::compute(const std::vector<StrideManifold>& strides, int samples) {
  status_ = Status::NotComputed;
  samples_.resize(0, 0);
  if (strides.empty() || samples < 3) {
    status_ = Status::NoStrides;
    return *this;
  }
  const int m = strides.front().spline().dimension();
  Eigen::MatrixXd acc = Eigen::MatrixXd::Zero(samples, m);
  for (const StrideManifold& s : strides) {
    if (s.info() != StrideManifold::Status::Ok) {
      status_ = Status::InvalidStride;
      return *this;
    }
    if (s.spline().dimension() != m) {
      status_ = Status::DimensionMismatch;
      return *this;
    }
    s.accumulateCyclic(acc);
  }
  samples_ = acc / static_cast<double>(strides.size());
  status_ = Status::Ok;
  return *this;
}

Eigen::VectorXd MeanManifold::mahalanobisProfile(const Eigen::VectorXd& eigenvalues) const {
  const Eigen::Index m = samples_.cols();
  return (samples_.array().square().rowwise() / eigenvalues.head(m).transpose().array())
      .rowwise()
      .sum()
      .matrix();
}

}  // namespace aspace::analysis
