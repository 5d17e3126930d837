#pragma once
// aspace::analysis — vector-valued interpolating cubic spline, natural or periodic (closed).
// Used for stride manifolds g_j(p) (natural), the p-action f (periodic) and resampling.
// Evaluation is allocation-free into a caller buffer.
#include <Eigen/Core>

namespace aspace::analysis {

class CubicSpline {
 public:
  enum class Boundary { Natural, Periodic };
  enum class Status { Ok, NotComputed, TooFewKnots, KnotsNotIncreasing, NonFinite, NotClosed };

  CubicSpline() = default;

  /// knots: N strictly increasing parameters; values: N x d (row i = point at knots(i)).
  /// Periodic: the last row must equal the first (the closing point at knots(N-1) = period end);
  /// the curve repeats with period knots(N-1) − knots(0). Natural needs N >= 2, periodic N >= 3.
  CubicSpline& compute(const Eigen::VectorXd& knots, const Eigen::MatrixXd& values,
                       Boundary boundary);

  Status info() const { return status_; }
  Boundary boundary() const { return boundary_; }
  int dimension() const { return static_cast<int>(values_.cols()); }
  int knotCount() const { return static_cast<int>(knots_.size()); }
  const Eigen::VectorXd& knots() const { return knots_; }
  const Eigen::MatrixXd& values() const { return values_; }
  double start() const { return knots_(0); }
  double end() const { return knots_(knots_.size() - 1); }

  /// Value, first and second derivative at t into out (size d; no allocation).
  /// Periodic: t is wrapped into the period. Natural: outside [start, end] the end cubic extends.
  /// Not computed (info() != Ok): out is NaN.
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> out) const;
  void derivative(double t, Eigen::Ref<Eigen::VectorXd> out) const;
  void secondDerivative(double t, Eigen::Ref<Eigen::VectorXd> out) const;
  Eigen::VectorXd operator()(double t) const;
  /// Segment index i with knots(i) <= t < knots(i+1) after wrapping; t is updated when wrapped.
  int segment(double& t) const;

 private:
  Status status_ = Status::NotComputed;
  Boundary boundary_ = Boundary::Natural;
  Eigen::VectorXd knots_;
  Eigen::MatrixXd values_;
  Eigen::MatrixXd second_;  // second derivatives at knots, N x d
};

}  // namespace aspace::analysis
