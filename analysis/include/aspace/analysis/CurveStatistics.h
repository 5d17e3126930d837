#pragma once
// aspace::analysis — the mean and sample SD, sample by sample, of curves of one shape (strides on one
// phase grid): one definition for CurveBand, StrideComparison and the clinical comparison.
#include <Eigen/Core>
#include <vector>

namespace aspace::analysis {

/// Mean and sample SD (n − 1; zero with one curve) of `curves` (at least one, all the shape of the
/// first; Eigen::MatrixXd or Eigen::VectorXd). Checks neither shape nor finiteness: the callers do.
template <class Curve>
void curveMeanSd(const std::vector<Curve>& curves, Curve& mean, Curve& sd) {
  mean = Curve::Zero(curves[0].rows(), curves[0].cols());
  for (const auto& c : curves) mean += c;
  mean /= static_cast<double>(curves.size());
  sd = Curve::Zero(mean.rows(), mean.cols());
  if (curves.size() < 2) return;
  for (const auto& c : curves) sd += (c - mean).cwiseAbs2();
  sd = (sd / static_cast<double>(curves.size() - 1)).cwiseSqrt();
}

}  // namespace aspace::analysis
