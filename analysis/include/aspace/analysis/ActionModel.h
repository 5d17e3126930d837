#pragma once
// aspace::analysis — the action model Γ = (Ω, K, f) of González et al. 2005 as a value type:
// the aSpace Ω = (E, Λ, x̄, m), the key-frames K, the p-action f (closed spline through K),
// the mean manifold and its Mahalanobis profile, and the provenance of the training strides.
// ModelFile (model/) stores it losslessly; ActionModelTrainer builds it.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "aspace/analysis/ASpace.h"
#include "aspace/analysis/KeyFrameDetector.h"
#include "aspace/analysis/PAction.h"
#include "aspace/analysis/StrikePhaseEstimator.h"
#include "aspace/analysis/Synchroniser.h"

namespace aspace::analysis {

struct ActionModel {
  struct KeyFrame {
    double p = 0.0;                  ///< phase on the mean manifold, [0, 1)
    double arc = 0.0;                ///< s_k on the p-action, [0, 1), s_0 = 0
    Eigen::VectorXd coords;          ///< m aSpace coordinates
    double gaitCyclePercent = 0.0;   ///< circular mean over training strides of the matched p, x100
    double gaitCycleSpreadPercent = 0.0;  ///< circular SD of the same, x100
  };
  /// How the model holds up when its training trials are resampled (`aspace train --bootstrap N`).
  struct KeyFrameStability {
    double presence = 0.0;                   ///< share of resamples with a key-frame matched to this one
    double lowPercent = 0.0, highPercent = 0.0;  ///< 2.5 / 97.5 % percentiles of its position, % of cycle
  };
  /// A key-frame the presence rule (KeyFramePresenceRule) left out of K and the p-action (model file 1.7).
  struct DroppedKeyFrame {
    int detectedIndex = 0;            ///< its index among the key-frames as detected (phase order)
    double p = 0.0;                   ///< phase on the mean manifold, [0, 1)
    double gaitCyclePercent = 0.0;    ///< its position as detected, % of cycle
    KeyFrameStability stability;      ///< why: its presence (below minPresence) and interval
  };
  struct Stability {
    int resamples = 0;                       ///< 0 = not measured
    std::vector<int> m, keyFrameCounts;      ///< per resample
    std::vector<double> explainedVariance;   ///< per resample, at its own m
    std::vector<KeyFrameStability> keyFrames;  ///< one per key-frame of this model (the kept ones)
    int unmatchedKeyFrames = 0;              ///< resampled key-frames near none of the detected ones
    /// The presence rule's share (model file 1.7): key-frames present in fewer resamples were
    /// dropped. 0 = no rule applied (1.6 files, `--keyframe-presence 0`): every detected key-frame kept.
    double minPresence = 0.0;
    std::vector<DroppedKeyFrame> dropped;    ///< ascending detectedIndex
    /// Index among the detected key-frames of each key-frame of this model, or empty (nothing dropped).
    std::vector<int> detectedIndex() const;
  };
  struct SkippedStride {
    int index = 0;       ///< position in the trainer's input
    std::string source;  ///< file name
    std::string reason;
  };

  std::string variant;                     ///< posture layout, e.g. "full-body-37", "lower-body-16"
  std::vector<std::string> dimensionNames; ///< n names (may be empty when the layout is unnamed)

  // Ω
  Eigen::VectorXd mean;          ///< x̄, n
  Eigen::MatrixXd eigenvectors;  ///< E, n x n, columns by descending eigenvalue
  Eigen::VectorXd eigenvalues;   ///< Λ, n, descending
  int m = 0;
  double varianceThreshold = 0.95;
  long long postureCount = 0;

  // K and f
  std::vector<KeyFrame> keyFrames;
  KeyFrameDetector::Options keyFrameRule;
  Eigen::MatrixXd meanManifold;         ///< S x m, row i at p = i / S
  Eigen::VectorXd mahalanobisProfile;   ///< S

  // Where each heel's causal Zeni peak sits in the training strides (for the online tracker's
  // heel-peak observations); unknown in models trained before model file 1.2.
  HeelPeakPhase rightHeelPeak, leftHeelPeak;
  // Where each heel's trough (farthest behind the pelvis) sits; unknown before model file 1.3.
  HeelPeakPhase rightHeelTrough, leftHeelTrough;

  // Stability under resampling of the training trials (model file 1.6; empty when not measured).
  Stability stability;

  // provenance
  std::vector<std::string> files;       ///< distinct sources of the strides used, in input order
  std::vector<std::string> markerSets;  ///< marker-set presets the training files were read with (distinct)
  int stridesUsed = 0;
  std::vector<SkippedStride> skipped;

  /// Models of other posture variants trained on the same strides (model file 1.5): a full-body
  /// model carries its lower-body twin. Empty in older files; a variant has none of its own.
  std::vector<ActionModel> variants;
  /// This model or one of its variants with posture layout `variant_tag` ("lower-body-16"), or null.
  const ActionModel* withVariant(const std::string& variant_tag) const;

  int dimension() const { return static_cast<int>(mean.size()); }
  int keyFrameCount() const { return static_cast<int>(keyFrames.size()); }
  ASpace aspace() const;
  /// k x m control points of the p-action (the key-frame coordinates) and their phases.
  Eigen::MatrixXd pActionControlPoints() const;
  Eigen::VectorXd pActionPhases() const;
  PAction pAction() const;
  Synchroniser::Reference synchronisationReference() const;
};

}  // namespace aspace::analysis
