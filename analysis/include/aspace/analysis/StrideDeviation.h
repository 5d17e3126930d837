#pragma once
// Online style deviation: accumulates, over one stride, the difference between the walker's
// posture and the reference posture at the tracked phase, per posture dimension. The online stage
// reads it at each stride completion (per-limb deviation in the stride summary) and starts again.
// Constant work per frame, no allocation after construction. The reference is row-major (a frame
// reads two contiguous rows) and may be shared by every session of one model, so thousands of
// concurrent sessions read one cache-warm copy instead of one cold copy each.
#include <Eigen/Core>
#include <memory>

namespace aspace::analysis {

class StrideDeviation {
 public:
  using Reference = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  /// `reference` is N x n: reference postures at phase i / N (the back-projected mean cycle).
  explicit StrideDeviation(const Eigen::MatrixXd& reference);
  /// The same, sharing `reference` (not null) with other instances.
  explicit StrideDeviation(std::shared_ptr<const Reference> reference);

  /// Adds one frame: posture x (n values, NaN entries are skipped) at gait phase `phase`.
  void add(const double* x, double phase);
  /// Writes per-dimension RMS difference (posture units) of the frames added since the last
  /// finish() into `rms` (size n; NaN where a dimension had no valid frame) and restarts.
  /// Returns the number of frames that were added.
  int finish(Eigen::Ref<Eigen::VectorXd> rms);
  int dimensions() const { return static_cast<int>(reference_->cols()); }

 private:
  std::shared_ptr<const Reference> reference_;
  Eigen::VectorXd sum_sq_;
  Eigen::VectorXi count_;
  int frames_ = 0;
};

}  // namespace aspace::analysis
