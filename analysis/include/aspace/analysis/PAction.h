#pragma once
// aspace::analysis — the p-action f (paper Eq. 15): a closed cubic spline through the k
// key-frames in aSpace coordinates, with each key-frame at its mean-manifold phase p_k as knot
// (the closing knot is p_0 + 1), reparameterised by arc length (ArcLength). Key-frame k's arc
// position s_k is measured from key-frame 0 and normalised by the total length: s_0 = 0.
#include <Eigen/Core>

#include "aspace/analysis/ArcLength.h"
#include "aspace/analysis/CubicSpline.h"

namespace aspace::analysis {

class PAction {
 public:
  enum class Status { Ok, NotComputed, TooFewKeyFrames, PhasesNotIncreasing, InvalidCurve, ZeroLength };

  /// keyFrames: k x m aSpace coordinates; phases: k increasing values in [0, 1).
  PAction& compute(const Eigen::MatrixXd& keyFrames, const Eigen::VectorXd& phases);

  Status info() const { return status_; }
  const CubicSpline& curve() const { return curve_; }
  const ArcLength& arcLength() const { return arc_; }
  const Eigen::MatrixXd& keyFrames() const { return keyFrames_; }
  const Eigen::VectorXd& phases() const { return phases_; }
  /// s_k, k values in [0, 1), s_0 = 0, increasing.
  const Eigen::VectorXd& keyFrameArcs() const { return arcs_; }
  /// Point of f at normalised arc position s ∈ [0, 1) from key-frame 0 (wraps).
  void evaluateAtArc(double s, Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  Status status_ = Status::NotComputed;
  Eigen::MatrixXd keyFrames_;
  Eigen::VectorXd phases_;
  Eigen::VectorXd arcs_;
  CubicSpline curve_;
  ArcLength arc_;
};

}  // namespace aspace::analysis
