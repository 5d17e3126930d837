#include "aspace/analysis/CubicSpline.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace aspace::analysis {

CubicSpline& CubicSpline::compute(const Eigen::VectorXd& knots, const Eigen::MatrixXd& values,
                                  Boundary boundary) {
  *this = CubicSpline();
  boundary_ = boundary;
  const Eigen::Index N = knots.size();
  if (values.rows() != N || N < (boundary == Boundary::Periodic ? 3 : 2) || values.cols() == 0) {
    status_ = Status::TooFewKnots;
    return *this;
  }
  if (!knots.allFinite() || !values.allFinite()) {
    status_ = Status::NonFinite;
    return *this;
  }
  for (Eigen::Index i = 1; i < N; ++i)
    if (!(knots(i) > knots(i - 1))) {
      status_ = Status::KnotsNotIncreasing;
      return *this;
    }
  if (boundary == Boundary::Periodic) {
    const double scale = 1.0 + values.cwiseAbs().maxCoeff();
    if ((values.row(N - 1) - values.row(0)).cwiseAbs().maxCoeff() > 1e-9 * scale) {
      status_ = Status::NotClosed;
      return *this;
    }
  }
  knots_ = knots;
  values_ = values;
  if (boundary == Boundary::Periodic) values_.row(N - 1) = values_.row(0);
  const Eigen::Index d = values.cols();
  second_ = Eigen::MatrixXd::Zero(N, d);
  const Eigen::VectorXd h = knots.tail(N - 1) - knots.head(N - 1);
  auto slope = [&](Eigen::Index i) {  // (y_{i+1} − y_i) / h_i as a row
    return ((values_.row(i + 1) - values_.row(i)) / h(i)).eval();
  };
  if (boundary == Boundary::Natural) {
    if (N > 2) {
      // Tridiagonal system for interior second derivatives (M_0 = M_{N-1} = 0): Thomas algorithm.
      const Eigen::Index n = N - 2;
      Eigen::VectorXd diag(n), upper(n);
      Eigen::MatrixXd rhs(n, d);
      for (Eigen::Index r = 0; r < n; ++r) {
        const Eigen::Index i = r + 1;
        diag(r) = 2.0 * (h(i - 1) + h(i));
        upper(r) = h(i);
        rhs.row(r) = 6.0 * (slope(i) - slope(i - 1));
      }
      for (Eigen::Index r = 1; r < n; ++r) {
        const double w = h(r) / diag(r - 1);  // lower(r) = h(i-1) = h(r)
        diag(r) -= w * upper(r - 1);
        rhs.row(r) -= w * rhs.row(r - 1);
      }
      second_.row(n) = rhs.row(n - 1) / diag(n - 1);
      for (Eigen::Index r = n - 2; r >= 0; --r)
        second_.row(r + 1) = (rhs.row(r) - upper(r) * second_.row(r + 2)) / diag(r);
    }
  } else {
    // Cyclic system over M_0..M_{N-2} (M_{N-1} = M_0). Closed curves here have few knots
    // (key-frames), so a dense LU is simple and cheap.
    const Eigen::Index n = N - 1;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    Eigen::MatrixXd rhs(n, d);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index prev = (i + n - 1) % n;  // segment before knot i
      A(i, prev) += h(prev);
      A(i, i) += 2.0 * (h(prev) + h(i));
      A(i, (i + 1) % n) += h(i);
      rhs.row(i) = 6.0 * (slope(i) - slope(prev));
    }
    const Eigen::MatrixXd M = A.partialPivLu().solve(rhs);
    second_.topRows(n) = M;
    second_.row(n) = M.row(0);
  }
  if (!second_.allFinite()) {
    status_ = Status::NonFinite;
    return *this;
  }
  status_ = Status::Ok;
  return *this;
}

int CubicSpline::segment(double& t) const {
  const Eigen::Index N = knots_.size();
  if (boundary_ == Boundary::Periodic) {
    const double period = end() - start();
    t = start() + (t - start()) - period * std::floor((t - start()) / period);
    if (t >= end()) t = start();
  }
  const double* begin = knots_.data();
  const double* it = std::upper_bound(begin, begin + N, t);
  Eigen::Index i = static_cast<Eigen::Index>(it - begin) - 1;
  return static_cast<int>(std::clamp<Eigen::Index>(i, 0, N - 2));
}

void CubicSpline::evaluate(double t, Eigen::Ref<Eigen::VectorXd> out) const {
  if (status_ != Status::Ok) {  // never a silent number from an unfitted spline
    out.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const int i = segment(t);
  const double h = knots_(i + 1) - knots_(i);
  const double a = knots_(i + 1) - t, b = t - knots_(i);
  out = (second_.row(i) * (a * a * a / (6.0 * h)) + second_.row(i + 1) * (b * b * b / (6.0 * h)) +
         (values_.row(i) / h - second_.row(i) * (h / 6.0)) * a +
         (values_.row(i + 1) / h - second_.row(i + 1) * (h / 6.0)) * b)
            .transpose();
}

void CubicSpline::derivative(double t, Eigen::Ref<Eigen::VectorXd> out) const {
  if (status_ != Status::Ok) {  // never a silent number from an unfitted spline
    out.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const int i = segment(t);
  const double h = knots_(i + 1) - knots_(i);
  const double a = knots_(i + 1) - t, b = t - knots_(i);
  out = (second_.row(i) * (-a * a / (2.0 * h)) + second_.row(i + 1) * (b * b / (2.0 * h)) +
         (values_.row(i + 1) - values_.row(i)) / h -
         (second_.row(i + 1) - second_.row(i)) * (h / 6.0))
            .transpose();
}

void CubicSpline::secondDerivative(double t, Eigen::Ref<Eigen::VectorXd> out) const {
  if (status_ != Status::Ok) {  // never a silent number from an unfitted spline
    out.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const int i = segment(t);
  const double h = knots_(i + 1) - knots_(i);
  const double a = knots_(i + 1) - t, b = t - knots_(i);
  out = (second_.row(i) * (a / h) + second_.row(i + 1) * (b / h)).transpose();
}

Eigen::VectorXd CubicSpline::operator()(double t) const {
  Eigen::VectorXd out(values_.cols());
  evaluate(t, out);
  return out;
}

}  // namespace aspace::analysis
