#pragma once
// aspace::analysis — the manifold g_j(p) of one stride: a natural cubic spline through the
// stride's aSpace projections over normalised time p ∈ [0, 1] (paper Eq. 12). Frame f of an
// F-frame stride sits at p = f / (F − 1); invalid frames are skipped (not knots).
#include <Eigen/Core>

#include "aspace/analysis/CubicSpline.h"

namespace aspace::analysis {

class StrideManifold {
 public:
  enum class Status { Ok, NotComputed, TooFewValidFrames, EndpointInvalid, NonFinite };
  using ValidFlags = Eigen::Array<bool, Eigen::Dynamic, 1>;

  /// Fewest valid frames a stride needs (a cubic through fewer is not a gait cycle).
  static constexpr int kMinValidFrames = 6;

  /// projections: F x m (row f = frame f). valid: size F or empty (all valid). The first and last
  /// frames (the foot strikes) must be valid: extrapolating the cycle's ends is invention.
  StrideManifold& compute(const Eigen::MatrixXd& projections, const ValidFlags& valid = ValidFlags());

  Status info() const { return status_; }
  const CubicSpline& spline() const { return spline_; }
  int frameCount() const { return frames_; }
  /// count samples at p = i / count, i = 0..count−1 (cyclic grid, p = 1 excluded): count x m.
  Eigen::MatrixXd sampleCyclic(int count) const;
  /// Adds the samples of sampleCyclic(count) into acc (count x m) without allocating.
  void accumulateCyclic(Eigen::Ref<Eigen::MatrixXd> acc) const;

 private:
  Status status_ = Status::NotComputed;
  CubicSpline spline_;
  int frames_ = 0;
};

}  // namespace aspace::analysis
