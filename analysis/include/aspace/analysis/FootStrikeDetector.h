#pragma once
// aspace::analysis — foot strikes from coordinates (Zeni, Richards & Higginson 2008): a heel
// strikes when it is farthest in front of the pelvis along the walking direction. Works on
// heading-normalised joints (pelvis at the horizontal origin, walking along +Z), so the signal is
// simply the heel's z; the ankle stands in when the marker set has no heel.
#include <vector>

#include "aspace/analysis/PostureSequence.h"

namespace aspace::analysis {

struct FootStrike {
  double time_s = 0.0;  ///< on the caller's clock (row 0 at t0)
  bool right = false;
};

class FootStrikeDetector {
 public:
  struct Options {
    double min_interval_s = 0.6;   ///< strikes of one foot are at least this far apart
    double min_forward_m = 0.05;   ///< the heel must be at least this far in front of the pelvis
    double min_prominence_m = 0.1; ///< peak height above the lowest point since the previous strike
    /// Contact refinement (0 = plain Zeni): strike = first time after the peak when the heel is
    /// within this height of its lowest point over the next contact_window_s.
    double contact_height_m = 0.002;
    double contact_window_s = 0.3;
  };

  FootStrikeDetector() = default;
  explicit FootStrikeDetector(Options o) : options_(o) {}

  /// Strikes of one foot: local maxima of the forward distance, refined to sub-frame time by a
  /// parabola through the peak and its neighbours. `t0` is the time of row 0.
  std::vector<double> detect(const PostureSequence& postures, bool right, double t0) const;
  /// The landmark rule of a whole trial: the heel when it is present (with the pelvis) at least half
  /// as often as the ankle, else the ankle (one landmark per trial, so the signal has no steps).
  static bool prefersHeel(const PostureSequence& postures, bool right);
  /// Both feet, sorted by time.
  std::vector<FootStrike> detectAll(const PostureSequence& postures, double t0) const;

 private:
  Options options_{};
};

}  // namespace aspace::analysis
