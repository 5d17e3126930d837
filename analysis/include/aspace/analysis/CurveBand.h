#pragma once
// aspace::analysis — mean ± SD band of aligned curves (one per stride, same phase grid) and the
// residual phase variance used to compare alignments (docs/aspace-model.md):
//   V = (1/U) Σ_u Σ_d var_j c_j(u, d)
// the across-stride sample variance, summed over dimensions and averaged over the U phase samples.
// A better alignment leaves less of the strides' timing differences in V.
#include <Eigen/Core>
#include <vector>

namespace aspace::analysis {

class CurveBand {
 public:
  enum class Status { Ok, NotComputed, TooFewCurves, ShapeMismatch, NonFinite };

  CurveBand& compute(const std::vector<Eigen::MatrixXd>& curves);

  Status info() const { return status_; }
  int count() const { return count_; }
  const Eigen::MatrixXd& mean() const { return mean_; }
  /// Sample SD (n − 1) across curves.
  const Eigen::MatrixXd& sd() const { return sd_; }
  double residualVariance() const { return sd_.array().square().rowwise().sum().mean(); }

 private:
  Status status_ = Status::NotComputed;
  int count_ = 0;
  Eigen::MatrixXd mean_, sd_;
};

}  // namespace aspace::analysis
