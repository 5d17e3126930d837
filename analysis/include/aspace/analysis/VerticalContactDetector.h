#pragma once
// aspace::analysis — foot strikes from the HEIGHT of one foot landmark alone (the heel, else the
// ankle), offline, at the recording's own rate: the kinematic truth `aspace evaluate` scores the
// online tracker against when a file has no annotated strikes (docs/accuracy.md).
//
// Why heights: the tracker's inputs are the aSpace posture and each landmark's FORWARD distance from
// the pelvis (OnlineStrikeDetector); it never sees a landmark's height or vertical velocity, so this
// criterion is never the tracker's input. (If the tracker ever fused heights, this could no longer
// be its truth.)
//
// The rule, per foot: the landmark is in swing once it rises above floor + swing_fraction × range
// (floor and range: 5th and 95th percentiles of its height over the trial; re-armed only after it
// has come back down, so jitter at the level counts once). When it next comes down through that
// level, its lowest height m over the following window_s (at least min_window_s of it before the
// trial ends) is its stance level for that contact, and the strike is the first instant (linear
// between samples) it is within band_m of m. The heel
// dips to m on impact; the ankle keeps sinking until the foot is flat, so its band is wider.
// Validated against every annotated strike in data/ (docs/accuracy.md, "The kinematic truth").
#include <vector>

#include "aspace/analysis/PostureSequence.h"

namespace aspace::analysis {

class VerticalContactDetector {
 public:
  struct Options {
    double swing_fraction = 0.3;  ///< swing level: floor + this × (p95 − p5) of the landmark's height
    double rearm_fraction = 0.4;  ///< must rise above floor + this × range before the next contact
    double window_s = 0.4;        ///< the stance level is the lowest height this long after the swing ends
    double min_window_s = 0.2;    ///< ... of which at least this much must be recorded
    double heel_band_m = 0.001;   ///< strike: within this of the stance level (heel)
    double ankle_band_m = 0.005;  ///< the same for an ankle (it sinks on until foot flat)
    double min_range_m = 0.03;    ///< a landmark that never rises this far above its floor has no contacts
  };

  VerticalContactDetector() = default;
  explicit VerticalContactDetector(Options o) : options_(o) {}

  /// Strike times from one landmark's heights (metres, NaN = missing) sampled at `rate_hz`,
  /// sample 0 at `t0`. `heel`: the landmark is a heel (else an ankle).
  std::vector<double> detect(const std::vector<double>& heights, double rate_hz, double t0, bool heel) const;
  /// The same on a posture sequence (its joints' heights, internal Y up): the heel of that foot when
  /// the trial has it (FootStrikeDetector::prefersHeel), else its ankle.
  std::vector<double> detect(const PostureSequence& postures, bool right, double t0) const;
  /// Whether detect(postures, right, ...) uses the heel.
  static bool usesHeel(const PostureSequence& postures, bool right);
  const Options& options() const { return options_; }

 private:
  Options options_{};
};

}  // namespace aspace::analysis
