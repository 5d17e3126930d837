#pragma once
// aspace::analysis — which key-frames survive resampling of the training trials (issue 18): given
// each key-frame's presence rate (the share of bootstrap resamples in which a key-frame matched it),
// keep those present in at least `minPresence` of the resamples and drop the others. A closed
// p-action needs `minKeyFrames` control points, so when the rule would leave fewer, the most present
// of the dropped ones are kept back (highest presence first, then the earlier one) and reported as
// kept below the rule. Indices are the key-frames' positions in phase order, as detected.
#include <vector>

namespace aspace::analysis {

class KeyFramePresenceRule {
 public:
  enum class Status { Ok, NotComputed, InvalidShare, InvalidPresence };
  struct Options {
    /// Share of resamples a key-frame must be present in; 0 keeps every key-frame.
    double minPresence = 0.8;
    int minKeyFrames = 3;  ///< KeyFrameDetector::Options::minKeyFrames
  };

  KeyFramePresenceRule() = default;
  explicit KeyFramePresenceRule(const Options& options) : options_(options) {}
  /// presence: one rate in [0, 1] per key-frame, in phase order.
  KeyFramePresenceRule& compute(const std::vector<double>& presence);

  Status info() const { return status_; }
  /// Ascending indices of the key-frames kept and dropped (together: every index once).
  const std::vector<int>& kept() const { return kept_; }
  const std::vector<int>& dropped() const { return dropped_; }
  /// Kept although below minPresence, because fewer than minKeyFrames would remain (subset of kept()).
  const std::vector<int>& keptBelowRule() const { return keptBelow_; }
  const Options& options() const { return options_; }

 private:
  Options options_;
  Status status_ = Status::NotComputed;
  std::vector<int> kept_, dropped_, keptBelow_;
};

}  // namespace aspace::analysis
