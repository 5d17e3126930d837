#include "aspace/analysis/StrideManifold.h"

namespace aspace::analysis {

StrideManifold& StrideManifold::compute(const Eigen::MatrixXd& projections, const ValidFlags& valid) {
  status_ = Status::NotComputed;
  spline_ = CubicSpline();
  const Eigen::Index F = projections.rows();
  frames_ = static_cast<int>(F);
  auto ok = [&](Eigen::Index f) { return valid.size() == 0 || valid(f); };
  if (valid.size() != 0 && valid.size() != F) {
    status_ = Status::TooFewValidFrames;
    return *this;
  }
  Eigen::Index used = 0;
  for (Eigen::Index f = 0; f < F; ++f) used += ok(f) ? 1 : 0;
  if (used < kMinValidFrames || F < 2) {
    status_ = Status::TooFewValidFrames;
    return *this;
  }
  if (!ok(0) || !ok(F - 1)) {
    status_ = Status::EndpointInvalid;
    return *this;
  }
  Eigen::VectorXd knots(used);
  Eigen::MatrixXd values(used, projections.cols());
  Eigen::Index r = 0;
  for (Eigen::Index f = 0; f < F; ++f) {
    if (!ok(f)) continue;
    knots(r) = static_cast<double>(f) / static_cast<double>(F - 1);
    values.row(r++) = projections.row(f);
  }
  spline_.compute(knots, values, CubicSpline::Boundary::Natural);
  status_ = spline_.info() == CubicSpline::Status::Ok ? Status::Ok : Status::NonFinite;
  return *this;
}

Eigen::MatrixXd StrideManifold::sampleCyclic(int count) const {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(count, spline_.dimension());
  accumulateCyclic(out);
  return out;
}

void StrideManifold::accumulateCyclic(Eigen::Ref<Eigen::MatrixXd> acc) const {
  Eigen::VectorXd y(spline_.dimension());
  const Eigen::Index count = acc.rows();
  for (Eigen::Index i = 0; i < count; ++i) {
    spline_.evaluate(static_cast<double>(i) / static_cast<double>(count), y);
    acc.row(i) += y.transpose();
  }
}

}  // namespace aspace::analysis
