#include "aspace/analysis/ArcLength.h"

#include <algorithm>
#include <cmath>

namespace aspace::analysis {
namespace {
double simpson(double fa, double fm, double fb, double h) { return h / 6.0 * (fa + 4.0 * fm + fb); }
}  // namespace

double ArcLength::speed(double t) const {
  curve_.derivative(t, scratch_);
  return scratch_.norm();
}

double ArcLength::integrate(double a, double b) const {
  if (!(b > a)) return 0.0;
  // Adaptive Simpson with an explicit stack (bounded depth: no recursion blow-up).
  struct Interval { double a, b, fa, fm, fb, whole, tol; int depth; };
  Interval stack[64];
  int top = 0;
  const double fa = speed(a), fb = speed(b), fm = speed(0.5 * (a + b));
  stack[top++] = {a, b, fa, fm, fb, simpson(fa, fm, fb, b - a), tolerance_, 0};
  double sum = 0.0;
  while (top > 0) {
    const Interval iv = stack[--top];
    const double m = 0.5 * (iv.a + iv.b);
    const double flm = speed(0.5 * (iv.a + m)), frm = speed(0.5 * (m + iv.b));
    const double left = simpson(iv.fa, flm, iv.fm, m - iv.a);
    const double right = simpson(iv.fm, frm, iv.fb, iv.b - m);
    const double delta = left + right - iv.whole;
    if (iv.depth >= 30 || top >= 62 || std::abs(delta) <= 15.0 * iv.tol) {
      sum += left + right + delta / 15.0;  // Richardson correction
    } else {
      stack[top++] = {iv.a, m, iv.fa, flm, iv.fm, left, 0.5 * iv.tol, iv.depth + 1};
      stack[top++] = {m, iv.b, iv.fm, frm, iv.fb, right, 0.5 * iv.tol, iv.depth + 1};
    }
  }
  return sum;
}

ArcLength& ArcLength::compute(const CubicSpline& curve, double tolerance) {
  curve_ = curve;
  status_ = Status::NotComputed;
  total_ = 0.0;
  if (curve.info() != CubicSpline::Status::Ok) {
    status_ = Status::InvalidCurve;
    return *this;
  }
  scratch_.resize(curve.dimension());
  const Eigen::VectorXd& knots = curve.knots();
  const Eigen::Index N = knots.size();
  double scale = 0.0;
  for (Eigen::Index i = 1; i < N; ++i)
    scale += (curve.values().row(i) - curve.values().row(i - 1)).norm();
  tolerance_ = tolerance * std::max(scale, 1e-300) / static_cast<double>(N - 1);
  cumulative_.resize(N);
  cumulative_(0) = 0.0;
  for (Eigen::Index i = 1; i < N; ++i) cumulative_(i) = cumulative_(i - 1) + integrate(knots(i - 1), knots(i));
  total_ = cumulative_(N - 1);
  status_ = total_ > 0.0 && std::isfinite(total_) ? Status::Ok : Status::ZeroLength;
  return *this;
}

double ArcLength::lengthAt(double t) const {
  if (status_ != Status::Ok) return 0.0;
  const Eigen::VectorXd& knots = curve_.knots();
  t = std::clamp(t, knots(0), knots(knots.size() - 1));
  const double* begin = knots.data();
  Eigen::Index i = std::upper_bound(begin, begin + knots.size(), t) - begin - 1;
  i = std::clamp<Eigen::Index>(i, 0, knots.size() - 2);
  return cumulative_(i) + integrate(knots(i), t);
}

double ArcLength::parameterAt(double s) const {
  if (status_ != Status::Ok) return 0.0;
  const Eigen::VectorXd& knots = curve_.knots();
  const double target = std::clamp(s, 0.0, 1.0) * total_;
  const double* begin = cumulative_.data();
  Eigen::Index i = std::upper_bound(begin, begin + cumulative_.size(), target) - begin - 1;
  i = std::clamp<Eigen::Index>(i, 0, knots.size() - 2);
  double lo = knots(i), hi = knots(i + 1);
  const double segLength = cumulative_(i + 1) - cumulative_(i);
  if (!(segLength > 0.0)) return lo;
  double t = lo + (target - cumulative_(i)) / segLength * (hi - lo);  // linear first guess
  for (int iter = 0; iter < 50; ++iter) {
    const double f = cumulative_(i) + integrate(knots(i), t) - target;
    if (std::abs(f) <= 1e-12 * total_) break;
    if (f > 0) hi = t; else lo = t;
    const double v = speed(t);
    double next = v > 0.0 ? t - f / v : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    t = next;
    if (hi - lo < 1e-15 * (1.0 + std::abs(hi))) break;
  }
  return t;
}

}  // namespace aspace::analysis
