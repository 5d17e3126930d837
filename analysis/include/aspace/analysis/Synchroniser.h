#pragma once
// aspace::analysis — synchronisation of a performance to a reference action (paper Sections
// 6-7, Eqs. 16-18; docs/method.md §7). The performance is a curve over one cycle (a stride manifold,
// or a performer's own closed p-action). Its points corresponding to the reference key-frames
// are found jointly as ONE monotone cyclic alignment (dynamic programming over curve samples x
// key-frames, whitened squared distance as cost), never key-frame by key-frame. The curve is then
// resampled so that its k-th key-frame falls at the reference s_k, uniformly by the curve's own
// arc length within each key-frame segment. The time warp (curve phase -> reference phase) is a result.
#include <Eigen/Core>

#include "aspace/analysis/ArcLength.h"
#include "aspace/analysis/CubicSpline.h"

namespace aspace::analysis {

class Synchroniser {
 public:
  enum class Status {
    Ok, NotComputed, InvalidReference, InvalidCurve, DimensionMismatch, NoCorrespondence
  };
  struct Reference {
    Eigen::MatrixXd keyFrames;  ///< k x m aSpace coordinates, in cycle order
    Eigen::VectorXd arcs;       ///< s_k: k increasing values in [0, 1), s_0 = 0
    Eigen::VectorXd weights;    ///< m cost weights (1 / λ_k: whitened distance)
    Eigen::VectorXd phases;     ///< expected curve phase of each key-frame (timing prior); may be empty
  };
  struct Options {
    int alignmentSamples = 0;  ///< curve samples for the DP; 0 = max(4 x knots, 120)
    int outputSamples = 100;   ///< synchronised samples at s_i = i / outputSamples
    double minSeparation = 0.02;  ///< least phase between consecutive matched key-frames (cyclic)
    /// Timing prior: adds timingWeight x (cyclic phase gap to Reference::phases(k))² to each match's
    /// cost. 0 (default) = none; needs Reference::phases.
    double timingWeight = 0.0;
  };

  Synchroniser() = default;
  Synchroniser(Reference reference, Options options);
  explicit Synchroniser(Reference reference) : Synchroniser(std::move(reference), Options{}) {}

  /// curve: one cycle over [curve.start(), curve.end()] (phase φ = (t − start) / period ∈ [0, 1)).
  Synchroniser& compute(const CubicSpline& curve);

  Status info() const { return status_; }
  /// Curve phase φ_k ∈ [0, 1) of each reference key-frame (for a stride: its p).
  const Eigen::VectorXd& keyFramePhases() const { return phases_; }
  /// Total whitened alignment cost of the chosen correspondences.
  double alignmentCost() const { return cost_; }
  /// Time warp: curve phase φ ∈ [0, 1) -> reference phase s ∈ [0, 1).
  double warp(double phi) const;
  /// warp at the F frames of a stride (frame f at p = f / (F − 1)).
  Eigen::VectorXd frameWarp(int frames) const;
  /// outputSamples x m synchronised curve, row i at reference phase s_i = i / outputSamples.
  const Eigen::MatrixXd& samples() const { return samples_; }
  /// Curve phase of each output sample (the inverse warp).
  const Eigen::VectorXd& samplePhases() const { return samplePhases_; }
  /// The inverse warp at any reference phase s (wrapped into [0, 1)): the curve phase φ ∈ [0, 1)
  /// that lands on s. samplePhases()(i) == curvePhase(i / outputSamples). NaN before compute().
  double curvePhase(double s) const;
  const Reference& reference() const { return reference_; }

 private:
  double ownArc(double unrolledPhi) const;          // curve's arc length from φ = 0, unrolled
  double phaseOfArc(double unrolledArc) const;      // inverse of ownArc
  double inverseWarp(double s) const;               // curve phase at reference phase s ∈ [0, 1)

  Reference reference_;
  Options options_;
  Status status_ = Status::NotComputed;
  CubicSpline curve_;
  ArcLength arc_;
  Eigen::VectorXd phases_;    // φ_k wrapped into [0, 1)
  Eigen::VectorXd unrolled_;  // φ_k unrolled: φ_0 ∈ [0,1), increasing, < φ_0 + 1
  Eigen::VectorXd ownArcs_;   // ownArc(φ_k), k + 1 values (last = φ_0 + 1)
  Eigen::MatrixXd samples_;
  Eigen::VectorXd samplePhases_;
  double cost_ = 0.0;
};

}  // namespace aspace::analysis
