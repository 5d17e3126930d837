#pragma once
#include <Eigen/Core>
#include <vector>

namespace aspace::analysis {

/// What the online phase tracker tracks against: the reference cycle of a trained action model,
/// sampled at N uniform steps of gait phase (phase i/N, 0 = right foot strike), in aSpace coordinates.
/// Built from an ActionModel by the caller; the tracker knows nothing of how it was trained.
struct PhaseReference {
  /// N x m: aSpace coordinates of the reference cycle at phase i / N.
  Eigen::MatrixXd samples;
  /// m: weights of the whitened distance d(y, φ) = Σ_k w_k (y_k − r_k(φ))². Calibrated on walkers
  /// left out of training (docs/method.md §9), not on the training strides.
  Eigen::VectorXd weights;
  /// Gait phase in [0, 1) of each key-frame, in cycle order.
  std::vector<double> keyframe_phase;
  /// Arc-length position in [0, 1) of each key-frame on the p-action (same order).
  std::vector<double> keyframe_arc;

  int phaseBins() const { return static_cast<int>(samples.rows()); }
  int dimensions() const { return static_cast<int>(samples.cols()); }
  /// Arc-length position of a gait phase: piecewise linear between key-frames, cyclic.
  double arcAtPhase(double phase) const;
  /// Empty string when usable, else what is wrong (sizes, non-finite values, unordered key-frames).
  std::string validate() const;
};

}  // namespace aspace::analysis
