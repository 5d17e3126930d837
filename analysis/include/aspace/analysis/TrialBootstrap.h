#pragma once
// aspace::analysis — intervals for the difference of two performers' mean curves by resampling
// trials, not strides (strides of one trial are not independent). Each performer is given as its
// trials' mean curves (U x n) and stride counts; a resample draws that performer's trials with
// replacement and pools their strides (the mean weighted by stride counts, as the point estimate
// weights every stride alike). Per dimension it gives percentile intervals of the offset (mean
// difference over the cycle), the shape RMS (RMS of the difference once the offset is removed), the
// RMS difference, and of the difference at every sample. Fixed seed: a report reruns to the same
// numbers. Meaningful only with several trials per performer (the caller decides how many).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace aspace::analysis {

class TrialBootstrap {
 public:
  enum class Status { Ok, NotComputed, TooFewTrials, ShapeMismatch };
  struct Options {
    int resamples = 1000;
    double level = 0.95;
    std::uint64_t seed = 18;
  };
  /// Offset, shape and RMS of a difference curve (one column).
  struct Effect {
    double offset = 0.0, shapeRms = 0.0, rms = 0.0;
  };
  static Effect effect(const Eigen::Ref<const Eigen::VectorXd>& difference);

  TrialBootstrap() = default;
  explicit TrialBootstrap(Options options) : options_(options) {}

  TrialBootstrap& compute(const std::vector<Eigen::MatrixXd>& trialMeansA, const std::vector<int>& stridesA,
                          const std::vector<Eigen::MatrixXd>& trialMeansB, const std::vector<int>& stridesB);

  Status info() const { return status_; }
  /// n values each: interval bounds of offset, shape RMS and RMS.
  const Eigen::VectorXd& offsetLow() const { return offsetLow_; }
  const Eigen::VectorXd& offsetHigh() const { return offsetHigh_; }
  const Eigen::VectorXd& shapeLow() const { return shapeLow_; }
  const Eigen::VectorXd& shapeHigh() const { return shapeHigh_; }
  const Eigen::VectorXd& rmsLow() const { return rmsLow_; }
  const Eigen::VectorXd& rmsHigh() const { return rmsHigh_; }
  /// U x n: interval of the difference at each sample.
  const Eigen::MatrixXd& differenceLow() const { return differenceLow_; }
  const Eigen::MatrixXd& differenceHigh() const { return differenceHigh_; }

 private:
  Options options_;
  Status status_ = Status::NotComputed;
  Eigen::VectorXd offsetLow_, offsetHigh_, shapeLow_, shapeHigh_, rmsLow_, rmsHigh_;
  Eigen::MatrixXd differenceLow_, differenceHigh_;
};

}  // namespace aspace::analysis
