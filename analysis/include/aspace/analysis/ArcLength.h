#pragma once
// aspace::analysis — arc-length reparameterisation of a cubic spline curve (Guenter & Parent
// 1990): arc length by adaptive Simpson quadrature of |c'(t)| per segment, inverted by Newton
// steps safeguarded by bisection. Arc positions are normalised to [0, 1] of the total length,
// measured from the curve's first knot.
#include <Eigen/Core>

#include "aspace/analysis/CubicSpline.h"

namespace aspace::analysis {

class ArcLength {
 public:
  enum class Status { Ok, NotComputed, InvalidCurve, ZeroLength };

  ArcLength() = default;
  /// tolerance: absolute error bound of each segment's integral, relative to the curve's chord scale.
  /// The curve is copied (value type: an ArcLength stays valid when the source goes away).
  ArcLength& compute(const CubicSpline& curve, double tolerance = 1e-10);

  Status info() const { return status_; }
  double totalLength() const { return total_; }
  /// Length from start() to t (t clamped into [start, end]).
  double lengthAt(double t) const;
  /// Normalised arc position s(t) = lengthAt(t) / totalLength() in [0, 1].
  double arcAt(double t) const { return lengthAt(t) / total_; }
  /// Parameter t with arcAt(t) = s (s clamped into [0, 1]).
  double parameterAt(double s) const;
  /// Cumulative length at each knot.
  const Eigen::VectorXd& knotLengths() const { return cumulative_; }
  const CubicSpline& curve() const { return curve_; }

 private:
  double speed(double t) const;
  double integrate(double a, double b) const;

  CubicSpline curve_;
  Status status_ = Status::NotComputed;
  Eigen::VectorXd cumulative_;
  double total_ = 0.0;
  double tolerance_ = 1e-10;
  mutable Eigen::VectorXd scratch_;  // derivative buffer: no allocation per evaluation
};

}  // namespace aspace::analysis
