#include "aspace/analysis/WelchTest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace aspace::analysis {
namespace {
// Continued fraction of the incomplete beta (modified Lentz), valid for x < (a + 1) / (a + b + 2).
double betaFraction(double x, double a, double b) {
  constexpr double tiny = 1e-300, eps = 1e-15;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + num * d; if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + num / c; if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + num * d; if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + num / c; if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return h;
}
}  // namespace

double WelchTest::incompleteBeta(double x, double a, double b) {
  if (!(x > 0.0)) return 0.0;
  if (!(x < 1.0)) return 1.0;
  const double logFront = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(logFront) * betaFraction(x, a, b) / a;
  return 1.0 - std::exp(logFront) * betaFraction(1.0 - x, b, a) / b;
}

double WelchTest::twoSidedP(double t, double df) {
  if (std::isnan(t) || !(df > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(t)) return 0.0;
  return incompleteBeta(df / (df + t * t), 0.5 * df, 0.5);
}

WelchTest::Result WelchTest::compute(double meanA, double varA, int nA, double meanB, double varB, int nB) {
  Result r;
  if (nA < 2 || nB < 2) {
    r.pValue = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  const double a = varA / nA, b = varB / nB, se2 = a + b;
  const double diff = meanA - meanB;
  if (!(se2 > 0.0)) {  // no spread in either group: any difference is certain, none is none
    r.t = diff == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), diff);
    r.degreesOfFreedom = nA + nB - 2.0;
    r.pValue = diff == 0.0 ? 1.0 : 0.0;
    return r;
  }
  r.t = diff / std::sqrt(se2);
  r.degreesOfFreedom = se2 * se2 / (a * a / (nA - 1.0) + b * b / (nB - 1.0));
  r.pValue = twoSidedP(r.t, r.degreesOfFreedom);
  return r;
}

Eigen::Array<bool, Eigen::Dynamic, 1> WelchTest::benjaminiHochberg(const Eigen::VectorXd& p, double q) {
  const Eigen::Index n = p.size();
  Eigen::Array<bool, Eigen::Dynamic, 1> reject = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(n, false);
  std::vector<Eigen::Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](Eigen::Index i, Eigen::Index j) {
    const double pi = std::isnan(p(i)) ? 2.0 : p(i), pj = std::isnan(p(j)) ? 2.0 : p(j);
    return pi < pj;
  });
  Eigen::Index last = -1;  // largest rank with p_(i) <= q i / n
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isnan(p(order[i])) && p(order[i]) <= q * double(i + 1) / double(n)) last = i;
  for (Eigen::Index i = 0; i <= last; ++i) reject(order[i]) = true;
  return reject;
}

}  // namespace aspace::analysis
