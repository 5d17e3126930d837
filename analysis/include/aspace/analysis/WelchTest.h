#pragma once
// aspace::analysis — Welch's unequal-variance t test and the Student t distribution it needs
// (regularised incomplete beta by Lentz's continued fraction), plus Benjamini-Hochberg control
// of the false discovery rate over a family of p-values.
#include <Eigen/Core>

namespace aspace::analysis {

class WelchTest {
 public:
  struct Result {
    double t = 0.0;
    double degreesOfFreedom = 0.0;
    double pValue = 1.0;  ///< two-sided
  };
  /// Means, sample variances (n − 1) and sizes of two groups; needs nA, nB >= 2.
  static Result compute(double meanA, double varA, int nA, double meanB, double varB, int nB);
  /// Two-sided p-value P(|T| >= |t|) of Student's t with df degrees of freedom.
  static double twoSidedP(double t, double df);
  /// Regularised incomplete beta I_x(a, b).
  static double incompleteBeta(double x, double a, double b);
  /// Benjamini-Hochberg: which p-values are rejected at false discovery rate q.
  static Eigen::Array<bool, Eigen::Dynamic, 1> benjaminiHochberg(const Eigen::VectorXd& p, double q);
};

}  // namespace aspace::analysis
