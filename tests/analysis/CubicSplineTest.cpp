#include "aspace/analysis/CubicSpline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aspace/analysis/ArcLength.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::analysis::ArcLength;
using aspace::analysis::CubicSpline;

TEST(CubicSpline, NaturalInterpolatesAndHasZeroEndCurvature) {
  Eigen::VectorXd t(6);
  t << 0.0, 0.1, 0.35, 0.5, 0.8, 1.0;
  Eigen::MatrixXd v(6, 2);
  for (int i = 0; i < 6; ++i) v.row(i) << std::sin(3 * t(i)), t(i) * t(i);
  CubicSpline s;
  ASSERT_EQ(s.compute(t, v, CubicSpline::Boundary::Natural).info(), CubicSpline::Status::Ok);
  Eigen::VectorXd out(2);
  for (int i = 0; i < 6; ++i) {
    s.evaluate(t(i), out);
    EXPECT_LT((out - v.row(i).transpose()).norm(), 1e-14);
  }
  s.secondDerivative(0.0, out);
  EXPECT_LT(out.norm(), 1e-12);
  s.secondDerivative(1.0, out);
  EXPECT_LT(out.norm(), 1e-12);
  // A natural spline reproduces a straight line exactly.
  Eigen::MatrixXd line(6, 1);
  line.col(0) = 2.0 * t.array() + 1.0;
  s.compute(t, line, CubicSpline::Boundary::Natural);
  EXPECT_NEAR(s(0.6)(0), 2.2, 1e-14);
  s.derivative(0.6, out.head(1));
  EXPECT_NEAR(out(0), 2.0, 1e-13);
}

TEST(CubicSpline, PeriodicIsC2AcrossTheSeam) {
  const int N = 9;
  Eigen::VectorXd t(N);
  Eigen::MatrixXd v(N, 3);
  for (int i = 0; i < N; ++i) {
    t(i) = 0.2 + i / double(N - 1) + (i > 0 && i < N - 1 ? 0.02 * std::sin(i) : 0.0);
    const double a = 2 * M_PI * (t(i) - 0.2);
    v.row(i) << std::cos(a), std::sin(2 * a), 0.5 * std::cos(3 * a);
  }
  v.row(N - 1) = v.row(0);
  CubicSpline s;
  ASSERT_EQ(s.compute(t, v, CubicSpline::Boundary::Periodic).info(), CubicSpline::Status::Ok);
  Eigen::VectorXd a(3), b(3);
  const double eps = 1e-9;
  s.evaluate(s.end() - eps, a); s.evaluate(s.start() + eps, b);
  EXPECT_LT((a - b).norm(), 1e-7);
  s.derivative(s.end() - eps, a); s.derivative(s.start() + eps, b);
  EXPECT_LT((a - b).norm(), 1e-6);
  s.secondDerivative(s.end() - eps, a); s.secondDerivative(s.start() + eps, b);
  EXPECT_LT((a - b).norm(), 1e-5);
  // Wrapping: one period later is the same point; knots are interpolated.
  s.evaluate(0.5 + 3.0, a); s.evaluate(0.5, b);
  EXPECT_LT((a - b).norm(), 1e-12);
  for (int i = 0; i < N; ++i) {
    s.evaluate(t(i), a);
    EXPECT_LT((a - v.row(i).transpose()).norm(), 1e-13);
  }
}

TEST(CubicSpline, BadInputIsReported) {
  Eigen::VectorXd t(3);
  t << 0, 0.5, 0.5;
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(3, 1);
  CubicSpline s;
  EXPECT_EQ(s.compute(t, v, CubicSpline::Boundary::Natural).info(), CubicSpline::Status::KnotsNotIncreasing);
  t << 0, 0.5, 1.0;
  v(2, 0) = 1.0;
  EXPECT_EQ(s.compute(t, v, CubicSpline::Boundary::Periodic).info(), CubicSpline::Status::NotClosed);
  EXPECT_EQ(s.compute(t.head(1), v.topRows(1), CubicSpline::Boundary::Natural).info(), CubicSpline::Status::TooFewKnots);
  v(1, 0) = std::nan("");
  EXPECT_EQ(s.compute(t, v, CubicSpline::Boundary::Natural).info(), CubicSpline::Status::NonFinite);
  Eigen::VectorXd out(1);
  s.evaluate(0.3, out);  // a failed fit evaluates to NaN, not to a number
  EXPECT_TRUE(std::isnan(out(0)));
}

TEST(ArcLength, CircleLengthAndUniformReparameterisation) {
  // Unevenly spaced knots on an ellipse: arc-length steps must still be uniform within 1 %.
  const int N = 13;
  Eigen::VectorXd t(N);
  Eigen::MatrixXd v(N, 2);
  for (int i = 0; i < N; ++i) {
    t(i) = std::pow(i / double(N - 1), 1.3);
    const double a = 2 * M_PI * i / (N - 1);
    v.row(i) << 2.0 * std::cos(a), std::sin(a);
  }
  v.row(N - 1) = v.row(0);
  CubicSpline s;
  ASSERT_EQ(s.compute(t, v, CubicSpline::Boundary::Periodic).info(), CubicSpline::Status::Ok);
  ArcLength arc;
  ASSERT_EQ(arc.compute(s).info(), ArcLength::Status::Ok);
  // Against a dense polyline of the same spline (the spline is not exactly the ellipse).
  double polyline = 0.0;
  Eigen::VectorXd a = s(0.0), b(2);
  for (int i = 1; i <= 200000; ++i) {
    s.evaluate(i / 200000.0, b);
    polyline += (b - a).norm();
    a = b;
  }
  EXPECT_NEAR(arc.totalLength(), polyline, 1e-8);
  EXPECT_NEAR(arc.totalLength(), 9.69, 0.1);  // close to the ellipse's perimeter 9.6884
  const int M = 200;
  Eigen::VectorXd prev = s(arc.parameterAt(0.0)), cur(2);
  double maxDev = 0.0;
  for (int i = 1; i <= M; ++i) {
    const double ti = arc.parameterAt(i / double(M));
    EXPECT_NEAR(arc.arcAt(ti), i / double(M), 1e-9);
    s.evaluate(ti, cur);
    maxDev = std::max(maxDev, std::abs((cur - prev).norm() / (arc.totalLength() / M) - 1.0));
    prev = cur;
  }
  EXPECT_LT(maxDev, 0.01);
}
}  // namespace ASPACE_TEST_FILE
