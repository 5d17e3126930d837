#include "aspace/analysis/PAction.h"

#include <cmath>

namespace aspace::analysis {

PAction& PAction::compute(const Eigen::MatrixXd& keyFrames, const Eigen::VectorXd& phases) {
  status_ = Status::NotComputed;
  const Eigen::Index k = keyFrames.rows();
  if (k < 2 || phases.size() != k) {
    status_ = Status::TooFewKeyFrames;
    return *this;
  }
  for (Eigen::Index i = 0; i < k; ++i)
    if (!(phases(i) >= 0.0 && phases(i) < 1.0) || (i > 0 && !(phases(i) > phases(i - 1)))) {
      status_ = Status::PhasesNotIncreasing;
      return *this;
    }
  keyFrames_ = keyFrames;
  phases_ = phases;
  Eigen::VectorXd knots(k + 1);
  knots.head(k) = phases;
  knots(k) = phases(0) + 1.0;
  Eigen::MatrixXd values(k + 1, keyFrames.cols());
  values.topRows(k) = keyFrames;
  values.row(k) = keyFrames.row(0);
  curve_.compute(knots, values, CubicSpline::Boundary::Periodic);
  if (curve_.info() != CubicSpline::Status::Ok) {
    status_ = Status::InvalidCurve;
    return *this;
  }
  arc_.compute(curve_);
  if (arc_.info() != ArcLength::Status::Ok) {
    status_ = Status::ZeroLength;
    return *this;
  }
  arcs_.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) arcs_(i) = arc_.knotLengths()(i) / arc_.totalLength();
  status_ = Status::Ok;
  return *this;
}

void PAction::evaluateAtArc(double s, Eigen::Ref<Eigen::VectorXd> out) const {
  s -= std::floor(s);
  curve_.evaluate(arc_.parameterAt(s), out);
}

}  // namespace aspace::analysis
