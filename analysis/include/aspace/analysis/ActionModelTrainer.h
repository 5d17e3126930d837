#pragma once
// aspace::analysis — trains an ActionModel from strides (docs/method.md §5-7): pooled PCA, one
// manifold per stride, mean manifold, Mahalanobis profile, key-frames, p-action with arc
// lengths, then every training stride is synchronised to report each key-frame's mean position
// in the gait cycle. Strides that cannot be used are skipped and recorded with the reason.
#include <optional>
#include <string>
#include <vector>

#include "aspace/analysis/ActionModel.h"
#include "aspace/analysis/Stride.h"

namespace aspace::analysis {

class ActionModelTrainer {
 public:
  enum class Status {
    Ok, NotComputed, NoUsableStride, TooFewStrides, PcaFailed, ManifoldFailed, KeyFramesFailed,
    PActionFailed, SynchronisationFailed
  };
  struct Options {
    double varianceThreshold = 0.95;
    int manifoldSamples = 200;
    KeyFrameDetector::Options keyFrames;
    std::string variant;
    std::vector<std::string> dimensionNames;  ///< if given, every stride must have this many columns
    /// A fixed Ω (e.g. the reference model's aspace()) instead of a PCA of these strides: builds a
    /// performer's own mean manifold, key-frames and p-action in the reference aSpace (Eqs. 16-18),
    /// whose p-action curve can then be synchronised to the reference.
    std::optional<ASpace> fixedSpace;
    /// Key-frames to leave out of K and the p-action: indices among the detected ones (phase order),
    /// e.g. those KeyFramePresenceRule drops. The others keep their order and are numbered 0, 1, ...
    std::vector<int> dropKeyFrames;
  };

  ActionModelTrainer() = default;
  explicit ActionModelTrainer(Options options) : options_(std::move(options)) {}

  ActionModelTrainer& compute(const std::vector<Stride>& strides);

  Status info() const { return status_; }
  /// Human-readable account of a failure (what was expected, what was found).
  const std::string& message() const { return message_; }
  const ActionModel& model() const { return model_; }
  /// Per used stride: its key-frame phases p (k values), from the synchronisation.
  const std::vector<Eigen::VectorXd>& strideKeyFramePhases() const { return strideKeyPhases_; }
  /// The key-frames as detected, before Options::dropKeyFrames (phase order).
  const std::vector<KeyFrameDetector::Peak>& detectedKeyFrames() const { return detected_; }

 private:
  Status fail(Status s, std::string message);

  Options options_;
  Status status_ = Status::NotComputed;
  std::string message_;
  ActionModel model_;
  std::vector<Eigen::VectorXd> strideKeyPhases_;
  std::vector<KeyFrameDetector::Peak> detected_;
};

}  // namespace aspace::analysis
