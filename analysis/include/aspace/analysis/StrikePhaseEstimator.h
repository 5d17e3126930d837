#pragma once
// aspace::analysis — where in the gait cycle each foot's heel is farthest forward (the Zeni peak
// that OnlineStrikeDetector finds causally) and farthest back (the trough, near its foot off),
// learned from training strides. The online tracker
// uses these phases to turn a detected heel peak into a direct observation of the phase
// (PhaseObservation), which anchors the aSpace tracker to the right foot strike of a walker the
// model has not seen (docs/online.md, "Heel-peak observations").
//
// The signal is the same on both paths: heel (ankle when the trial has no heel) forward of the
// pelvis along the walking direction, in heading-normalised joints, run through the same causal
// detector; only the training side knows the strides' strike times.
#include <cmath>
#include <limits>
#include <vector>

#include "aspace/analysis/Joint.h"
#include "aspace/analysis/OnlineStrikeDetector.h"
#include "aspace/analysis/PostureSequence.h"
#include "aspace/analysis/StrideSegmenter.h"

namespace aspace::analysis {

/// Circular mean and SD (cycles) of one foot's heel-peak phase over training strides.
struct HeelPeakPhase {
  double phase = std::numeric_limits<double>::quiet_NaN();  ///< [0, 1); NaN when never measured
  double sd = std::numeric_limits<double>::quiet_NaN();
  int strides = 0;
  bool known() const { return strides > 0 && std::isfinite(phase); }
};

class StrikePhaseEstimator {
 public:
  /// Forward distance (m) of the heel, else the ankle, from the pelvis in heading-normalised joints;
  /// NaN when neither or the pelvis is missing. `use_heel` picks the landmark for a whole trial
  /// (FootStrikeDetector::prefersHeel offline).
  static double forwardDistance(const JointFrame& joints, bool right, bool use_heel);

  /// Phase in [0, 1) of the first causal heel peak of the foot inside each stride (NaN if none),
  /// running OnlineStrikeDetector over the whole trial from row 0 (at t0). `trough`: the heel's
  /// trough instead (the detector on the negated distance: farthest behind the pelvis).
  static std::vector<double> strideHeelPeaks(const PostureSequence& postures, double t0,
                                             const std::vector<StrideSpan>& strides, bool right,
                                             OnlineStrikeDetector::Options options = {}, bool trough = false);
  /// Circular mean and SD of the finite phases.
  static HeelPeakPhase aggregate(const std::vector<double>& phases);
};

}  // namespace aspace::analysis
