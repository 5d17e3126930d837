#include "aspace/analysis/StrideComparison.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analysis/SyntheticGait.h"
#include "aspace/analysis/CurveBand.h"
#include "aspace/analysis/CurvePermutationTest.h"
#include "aspace/analysis/TrialBootstrap.h"
#include "aspace/analysis/WelchTest.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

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
  EXPECT_EQ(cmp.compute({}, B, {"u", "a", "b", "c", "d"}).info(), StrideComparison::Status::TooFewStrides);
  // rms² = offset² + shape² for every dimension; a pure offset has no shape.
  ASSERT_EQ(cmp.compute(A, B, {"u", "hip.elev", "hip.lat", "thigh.elev", "thigh.lat"}).info(), StrideComparison::Status::Ok);
  for (const auto& x : cmp.dimensions())
    EXPECT_NEAR(x.rmsDifference * x.rmsDifference, x.offset * x.offset + x.shapeRms * x.shapeRms, 1e-9) << x.name;
  EXPECT_NEAR(cmp.dimensions()[3].offset, -5.0, 1e-12);
  EXPECT_NEAR(cmp.dimensions()[3].shapeRms, 0.0, 1e-9);
  EXPECT_EQ(cmp.limbRankingByOffset()[0].name, "thigh");
  EXPECT_NEAR(cmp.limbRankingByShape()[0].shapeRms, 0.0, 1e-9);
  // Eight curves, no trials given: each curve its own unit, 8 vs 8 -> 2000 random relabellings.
  EXPECT_TRUE(cmp.inference().computed);
  EXPECT_EQ(cmp.inference().permutations, 2000);
  EXPECT_FALSE(cmp.inference().exhaustive);
  // The 5° offset lies far outside its trial-bootstrap interval's opposite sign and inside its own.
  EXPECT_LE(cmp.dimensions()[3].offsetInterval.low, -5.0 + 1e-9);
  EXPECT_GE(cmp.dimensions()[3].offsetInterval.high, -5.0 - 1e-9);
}

// Golden values worked by hand: units A {0, 1}, B {2, 4}, one sample. Welch t = −2.5 / sqrt(1.25);
// the 6 relabellings give |t| 2.236 (twice), 0.832 (twice), 0.243 (twice): p = 2 / 6, and the
// critical value (6th of 6) is the observed |t| itself, so nothing exceeds it.
TEST(CurvePermutationTest, ExhaustiveRelabellingsGoldenValues) {
  auto unit = [](double v) { return Eigen::MatrixXd::Constant(1, 1, v); };
  CurvePermutationTest test;
  ASSERT_EQ(test.compute({unit(0), unit(1)}, {unit(2), unit(4)}).info(), CurvePermutationTest::Status::Ok);
  EXPECT_TRUE(test.exhaustive());
  EXPECT_EQ(test.permutations(), 6);
  EXPECT_NEAR(test.t()(0, 0), -2.5 / std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(test.pValue()(0), 2.0 / 6.0, 1e-12);
  EXPECT_NEAR(test.threshold()(0), 2.5 / std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(test.overallPValue(), 2.0 / 6.0, 1e-12);
  EXPECT_EQ(test.compute({unit(0)}, {unit(2), unit(4)}).info(), CurvePermutationTest::Status::TooFewUnits);
}

// With 3 units a side the 20 relabellings come in mirrored pairs: p >= 0.1 however large the effect,
// so nothing is significant at 0.05. With 3 vs 4 (35 relabellings) a large effect reaches p = 1/35.
TEST(CurvePermutationTest, SmallDesignsHaveAFloorOnP) {
  auto curve = [](double level, double wobble) {
    Eigen::MatrixXd c(50, 2);
    for (int u = 0; u < 50; ++u) c.row(u) << level + wobble * std::sin(0.3 * u), std::cos(0.1 * u) + wobble;
    return c;
  };
  const std::vector<Eigen::MatrixXd> a = {curve(0, 0.1), curve(0.2, -0.1), curve(0.1, 0.05)};
  std::vector<Eigen::MatrixXd> b = {curve(10, 0.1), curve(10.2, 0.0), curve(9.9, -0.05)};
  CurvePermutationTest test;
  ASSERT_EQ(test.compute(a, b).info(), CurvePermutationTest::Status::Ok);
  EXPECT_EQ(test.permutations(), 20);
  EXPECT_NEAR(test.pValue()(0), 0.1, 1e-12);
  EXPECT_FALSE((test.t().col(0).array().abs() > test.threshold()(0)).any());
  b.push_back(curve(10.1, 0.02));
  ASSERT_EQ(test.compute(a, b).info(), CurvePermutationTest::Status::Ok);
  EXPECT_EQ(test.permutations(), 35);
  EXPECT_NEAR(test.pValue()(0), 1.0 / 35.0, 1e-12);
  EXPECT_TRUE((test.t().col(0).array().abs() > test.threshold()(0)).all());
}

// Strides of one trial are not independent: copying every stride of a trial five times (what a long
// trial with many strides looks like to a stride-level test) changes nothing at the trial level,
// and two trials per performer give no inference at all, whatever the stride count.
TEST(StrideComparison, TrialsAreTheUnitsNotStrides) {
  auto curve = [](double level, double phase) {
    Eigen::MatrixXd c(40, 1);
    for (int u = 0; u < 40; ++u) c(u, 0) = level + 0.05 * std::sin(0.2 * u + phase);
    return c;
  };
  std::vector<Eigen::MatrixXd> a, b, a5;
  std::vector<int> ta, tb, ta5;
  for (int trial = 0; trial < 4; ++trial) {
    a.push_back(curve(0.01 * trial, trial));
    ta.push_back(trial);
    b.push_back(curve(0.02 + 0.01 * trial, 2 * trial));
    tb.push_back(trial);
    for (int k = 0; k < 5; ++k) {
      a5.push_back(a.back());
      ta5.push_back(trial);
    }
  }
  StrideComparison one, five;
  ASSERT_EQ(one.compute(a, b, {"x"}, ta, tb).info(), StrideComparison::Status::Ok);
  ASSERT_EQ(five.compute(a5, b, {"x"}, ta5, tb).info(), StrideComparison::Status::Ok);
  EXPECT_EQ(five.inference().trialsA, 4);
  EXPECT_EQ(five.inference().stridesA, 20);
  EXPECT_LT((one.dimensions()[0].t - five.dimensions()[0].t).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_DOUBLE_EQ(one.dimensions()[0].pValue, five.dimensions()[0].pValue);
  EXPECT_EQ(one.dimensions()[0].significantShare, five.dimensions()[0].significantShare);
  // 10 strides per side from 2 trials each: descriptive, with the reason; nothing significant.
  std::vector<Eigen::MatrixXd> x, y;
  std::vector<int> tx, ty;
  for (int k = 0; k < 10; ++k) {
    x.push_back(curve(0.0, k));
    tx.push_back(k % 2);
    y.push_back(curve(0.5, k));
    ty.push_back(k % 2);
  }
  StrideComparison two;
  ASSERT_EQ(two.compute(x, y, {"x"}, tx, ty).info(), StrideComparison::Status::Ok);
  EXPECT_FALSE(two.inference().computed);
  EXPECT_EQ(two.inference().trialsA, 2);
  EXPECT_NE(two.inference().reason.find("needs at least 3 trials per performer"), std::string::npos) << two.inference().reason;
  EXPECT_EQ(two.dimensions()[0].significantShare, 0.0);
  EXPECT_EQ(two.dimensions()[0].t.size(), 0);
  EXPECT_FALSE(std::isfinite(two.dimensions()[0].offsetInterval.low));
  EXPECT_NEAR(two.dimensions()[0].offset, -0.5 * 180 / M_PI, 1e-9);
  // One stride a side: the curves are compared, no band, no test.
  StrideComparison single;
  ASSERT_EQ(single.compute({x[0]}, {y[0]}, {"x"}).info(), StrideComparison::Status::Ok);
  EXPECT_FALSE(single.inference().bands);
  EXPECT_FALSE(single.inference().computed);
  EXPECT_NE(single.inference().reason.find("no SD band"), std::string::npos);
  EXPECT_EQ(single.dimensions()[0].sdA.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(single.dimensions()[0].rmsDifference, 0.5 * 180 / M_PI, 1e-9);
}

// Intervals by resampling trials: identical trials leave no spread (the interval is the point);
// the identity rms² = offset² + shape² holds for any curve.
TEST(TrialBootstrap, IntervalsFromTrialsGoldenValues) {
  Eigen::VectorXd d(4);
  d << 1, 3, -1, 5;
  const auto e = TrialBootstrap::effect(d);
  EXPECT_DOUBLE_EQ(e.offset, 2.0);
  EXPECT_DOUBLE_EQ(e.rms, 3.0);  // sqrt(36 / 4)
  EXPECT_DOUBLE_EQ(e.shapeRms, std::sqrt(5.0));  // deviations -1, 1, -3, 3
  const Eigen::MatrixXd flat = Eigen::MatrixXd::Constant(10, 1, 2.0), zero = Eigen::MatrixXd::Zero(10, 1);
  TrialBootstrap boot;
  ASSERT_EQ(boot.compute({flat, flat, flat}, {2, 3, 1}, {zero, zero, zero}, {1, 1, 1}).info(), TrialBootstrap::Status::Ok);
  EXPECT_DOUBLE_EQ(boot.offsetLow()(0), 2.0);
  EXPECT_DOUBLE_EQ(boot.offsetHigh()(0), 2.0);
  EXPECT_NEAR(boot.shapeHigh()(0), 0.0, 1e-12);
  // Trials at 0, 1, 2 (one stride each) against 0: the offset's interval lies within [0, 2] and
  // contains the point estimate 1; deterministic (fixed seed).
  TrialBootstrap again;
  const Eigen::MatrixXd one = Eigen::MatrixXd::Constant(10, 1, 1.0);
  boot.compute({zero, one, flat}, {1, 1, 1}, {zero, zero, zero}, {1, 1, 1});
  again.compute({zero, one, flat}, {1, 1, 1}, {zero, zero, zero}, {1, 1, 1});
  EXPECT_GE(boot.offsetLow()(0), 0.0);
  EXPECT_LE(boot.offsetHigh()(0), 2.0);
  EXPECT_LT(boot.offsetLow()(0), 1.0);
  EXPECT_GT(boot.offsetHigh()(0), 1.0);
  EXPECT_EQ(boot.offsetLow()(0), again.offsetLow()(0));
  EXPECT_NEAR(boot.differenceHigh()(3, 0), boot.offsetHigh()(0), 1e-12);  // a flat difference: every sample alike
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
}  // namespace ASPACE_TEST_FILE
