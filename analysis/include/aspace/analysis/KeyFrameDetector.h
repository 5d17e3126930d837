#pragma once
// aspace::analysis — key-frames: local maxima of the Mahalanobis profile d along the cyclic mean
// manifold (the least likely postures, paper Section 5).
// Rule against spurious maxima (documented in docs/aspace-model.md):
//  1. a cyclic local maximum must have prominence >= minProminence x (max d − min d), where
//     prominence is its height above the higher of the two lowest points separating it from
//     a higher peak on either side (the global maximum: above the global minimum);
//  2. of maxima closer than minSeparation in p (cyclic), only the highest is kept.
// Each kept maximum's p is refined by a parabola through the three samples around it.
#include <Eigen/Core>
#include <vector>

namespace aspace::analysis {

class KeyFrameDetector {
 public:
  enum class Status { Ok, NotComputed, TooFewSamples, FlatProfile, TooFewKeyFrames, NonFinite };
  struct Options {
    double minProminence = 0.05;  ///< fraction of the profile's range
    double minSeparation = 0.05;  ///< in normalised time p (cyclic)
    int minKeyFrames = 3;         ///< fewer cannot shape a closed p-action
  };
  struct Peak {
    double p;           ///< refined position in [0, 1)
    int sample;         ///< index of the maximal sample
    double value;       ///< d at the sample
    double prominence;  ///< absolute
  };

  KeyFrameDetector() = default;
  explicit KeyFrameDetector(const Options& options) : options_(options) {}
  /// profile: d at cyclic samples p_i = i / S.
  KeyFrameDetector& compute(const Eigen::VectorXd& profile);

  Status info() const { return status_; }
  int count() const { return static_cast<int>(peaks_.size()); }
  /// Kept key-frames sorted by p.
  const std::vector<Peak>& keyFrames() const { return peaks_; }
  const Options& options() const { return options_; }

 private:
  Options options_;
  Status status_ = Status::NotComputed;
  std::vector<Peak> peaks_;
};

}  // namespace aspace::analysis
