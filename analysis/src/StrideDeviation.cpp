#include "aspace/analysis/StrideDeviation.h"

#include <cmath>
#include <limits>

namespace aspace::analysis {

StrideDeviation::StrideDeviation(const Eigen::MatrixXd& reference)
    : StrideDeviation(std::make_shared<const Reference>(reference)) {}

StrideDeviation::StrideDeviation(std::shared_ptr<const Reference> reference)
    : reference_(std::move(reference)),
      sum_sq_(Eigen::VectorXd::Zero(reference_->cols())),
      count_(Eigen::VectorXi::Zero(reference_->cols())) {}

void StrideDeviation::add(const double* x, double phase) {
  const Reference& reference = *reference_;
  const int bins = static_cast<int>(reference.rows());
  if (bins == 0 || !std::isfinite(phase)) return;
  // Linear interpolation of the reference between the two neighbouring phase samples.
  const double pos = (phase - std::floor(phase)) * bins;
  const int i0 = static_cast<int>(pos) % bins;
  const int i1 = (i0 + 1) % bins;
  const double a = pos - std::floor(pos);
  const double* row0 = reference.data() + static_cast<Eigen::Index>(i0) * reference.cols();
  const double* row1 = reference.data() + static_cast<Eigen::Index>(i1) * reference.cols();
  for (int k = 0; k < reference.cols(); ++k) {
    if (!std::isfinite(x[k])) continue;
    const double ref = (1 - a) * row0[k] + a * row1[k];
    const double d = x[k] - ref;
    sum_sq_[k] += d * d;
    ++count_[k];
  }
  ++frames_;
}

int StrideDeviation::finish(Eigen::Ref<Eigen::VectorXd> rms) {
  for (int k = 0; k < sum_sq_.size(); ++k)
    rms[k] = count_[k] > 0 ? std::sqrt(sum_sq_[k] / count_[k]) : std::numeric_limits<double>::quiet_NaN();
  const int frames = frames_;
  sum_sq_.setZero();
  count_.setZero();
  frames_ = 0;
  return frames;
}

}  // namespace aspace::analysis
