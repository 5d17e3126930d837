#pragma once
// aspace::analysis — baseline alignment: plain linear time normalisation of a stride to 101
// samples at 0 %, 1 %, ..., 100 % of the gait cycle (both foot strikes included), by a natural
// cubic spline through the valid frames. Its warp is linear: frame f of F -> phase f / (F − 1).
#include <Eigen/Core>

namespace aspace::analysis {

class LinearTimeNormaliser {
 public:
  enum class Status { Ok, NotComputed, TooFewValidFrames, EndpointInvalid, NonFinite };
  using ValidFlags = Eigen::Array<bool, Eigen::Dynamic, 1>;
  static constexpr int kSamples = 101;

  /// values: F x d (postures or aSpace coordinates); valid: size F or empty.
  LinearTimeNormaliser& compute(const Eigen::MatrixXd& values, const ValidFlags& valid = ValidFlags());

  Status info() const { return status_; }
  /// 101 x d; row i at i % of the cycle.
  const Eigen::MatrixXd& samples() const { return samples_; }
  static double phase(int sample) { return sample / 100.0; }
  /// The linear warp (frame time -> phase) of an F-frame stride.
  static double warp(int frame, int frames) { return frames > 1 ? double(frame) / (frames - 1) : 0.0; }

 private:
  Status status_ = Status::NotComputed;
  Eigen::MatrixXd samples_;
};

}  // namespace aspace::analysis
