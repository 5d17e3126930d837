#include "aspace/analysis/StrideComparison.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/SyntheticGait.h"
#include "aspace/analysis/CurveBand.h"
#include "aspace/analysis/WelchTest.h"

using namespace aspace::analysis;

TEST(WelchTest, StudentTAndIncompleteBetaGoldenValues) {
  // Closed forms: df = 1 (Cauchy) and df = 2; I_x(a, 1) = x^a; I_x(1, b) = 1 − (1 − x)^b.
  for (double t : {0.1, 1.0, 3.7, 25.0}) {
    EXPECT_NEAR(WelchTest::twoSidedP(t, 1.0), 1.0 - 2.0 / M_PI * std::atan(t), 1e-13);
    EXPECT_NEAR(WelchTest::twoSidedP(-t, 2.0), 1.0 - t / std::sqrt(2.0 + t * t), 1e-13);
  }
  EXPECT_NEAR(WelchTest::incompleteBeta(0.3, 2.5, 1.0), std::pow(0.3, 2.5), 1e-14);
  EXPECT_NEAR(WelchTest::incompleteBeta(0.8, 1.0, 3.2), 1.0 - std::pow(0.2, 3.2), 1e-14);
  // Numerical integration of the t density (midpoint rule, 2e5 cells) gave these.
  EXPECT_NEAR(WelchTest::twoSidedP(2.0, 10.0), 0.07338803477044953, 1e-9);
  EXPECT_NEAR(WelchTest::twoSidedP(1.5, 3.7), 0.21359816920209618, 1e-9);
  // Welch on a = {1, 2, 3.5, 4, 2.2}, b = {3.1, 4.2, 5, 3.9, 6.1, 4.4}.
  const auto r = WelchTest::compute(2.54, 1.458, 5, 4.45, 1.043, 6);
  EXPECT_NEAR(r.t, -2.79965570160944, 1e-12);
  EXPECT_NEAR(r.degreesOfFreedom, 7.934736433067095, 1e-12);
  EXPECT_NEAR(r.pValue, 0.023397844042279927, 1e-9);
  EXPECT_TRUE(std::isnan(WelchTest::compute(1, 1, 1, 2, 1, 5).pValue));
}

TEST(WelchTest, BenjaminiHochberg) {
  Eigen::VectorXd p(6);
  p << 0.001, 0.8, 0.012, 0.04, 0.03, 0.5;
  // Sorted: 0.001 (<=0.0083), 0.012 (<=0.0167), 0.03 (<=0.025? no), 0.04 (<=0.0333? no) -> 2 rejected.
  const auto reject = WelchTest::benjaminiHochberg(p, 0.05);
  EXPECT_TRUE(reject(0));
  EXPECT_TRUE(reject(2));
  EXPECT_FALSE(reject(1) || reject(3) || reject(4) || reject(5));
  p(4) = 0.02;  // now 0.001, 0.012, 0.02 (<=0.025) pass, and 0.04 (<=0.0333? no)
  EXPECT_EQ(WelchTest::benjaminiHochberg(p, 0.05).count(), 3);
}

TEST(StrideComparison, OffsetLimbIsRankedFirstWithExactFigures) {
  aspace::testing::SyntheticGait gait(5);
  const int U = 100, J = 8;
  const double offset = 5.0 * M_PI / 180.0;
  std::vector<Eigen::MatrixXd> A, B;
  for (int j = 0; j < J; ++j) {
    Eigen::MatrixXd c(U, 5);
    for (int u = 0; u < U; ++u) c.row(u) = gait.posture(u / double(U)).transpose();
    c.array() += 0.01 * (j - 3.5);  // stride-to-stride spread, identical in both performers
    A.push_back(c);
    c.col(3).array() += offset;
    c.col(4).array() += 0.5 * offset;
    B.push_back(c);
  }
  StrideComparison::Options options;
  options.angular = {false, true, true, true, true};
  options.limbs = {"pelvis", "hip", "hip", "thigh", "thigh"};
  StrideComparison cmp(options);
  ASSERT_EQ(cmp.compute(A, B, {"u", "hip.elev", "hip.lat", "thigh.elev", "thigh.lat"}).info(),
            StrideComparison::Status::Ok);
  const auto& d = cmp.dimensions();
  EXPECT_NEAR(d[3].rmsDifference, 5.0, 1e-12);  // degrees, B − A = +5°: A − B = −5°
  EXPECT_NEAR(d[3].difference(17), -5.0, 1e-12);
  EXPECT_NEAR(d[3].maxAbsDifference, 5.0, 1e-12);
  EXPECT_NEAR(d[4].rmsDifference, 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(d[3].significantShare, 1.0);
  EXPECT_DOUBLE_EQ(d[1].significantShare, 0.0);
  EXPECT_NEAR(d[1].rmsDifference, 0.0, 1e-12);
  // SD of {0.01 (j − 3.5)}, j = 0..7, in degrees.
  EXPECT_NEAR(d[3].sdA(0), 0.01 * std::sqrt(42.0 / 7.0) * 180.0 / M_PI, 1e-9);
  // Range of motion of the mean curve, degrees; u stays in its own unit.
  Eigen::VectorXd base(U);
  for (int u = 0; u < U; ++u) base(u) = gait.posture(u / double(U))(3);
  EXPECT_NEAR(d[3].rangeA, (base.maxCoeff() - base.minCoeff()) * 180.0 / M_PI, 1e-9);
  EXPECT_FALSE(d[0].angular);
  ASSERT_EQ(cmp.limbRanking().size(), 3u);
  EXPECT_EQ(cmp.limbRanking()[0].name, "thigh");
  EXPECT_NEAR(cmp.limbRanking()[0].rmsDifference, std::sqrt((25.0 + 6.25) / 2.0), 1e-12);
  EXPECT_EQ(cmp.compute(A, B, {"too", "few"}).info(), StrideComparison::Status::NamesMismatch);
  EXPECT_EQ(cmp.compute({A[0]}, B, {"u", "a", "b", "c", "d"}).info(), StrideComparison::Status::TooFewStrides);
}

TEST(CurveBand, MeanSdAndResidualVariance) {
  std::vector<Eigen::MatrixXd> curves;
  for (int j = 0; j < 4; ++j) curves.push_back(Eigen::MatrixXd::Constant(3, 2, double(j)));
  CurveBand band;
  ASSERT_EQ(band.compute(curves).info(), CurveBand::Status::Ok);
  EXPECT_DOUBLE_EQ(band.mean()(1, 1), 1.5);
  EXPECT_NEAR(band.sd()(2, 0), std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(band.residualVariance(), 2.0 * 5.0 / 3.0, 1e-14);
  curves[2].resize(2, 2);
  EXPECT_EQ(band.compute(curves).info(), CurveBand::Status::ShapeMismatch);
}
