#pragma once
// aspace::analysis — causal foot-strike detection for one foot, frame by frame (the online
// counterpart of FootStrikeDetector's Zeni rule): the heel strikes when it is farthest in front of
// the pelvis. A peak at frame f is known once frame f + 1 arrives, so detection lags one frame; the
// peak time is refined to sub-frame by a parabola through the three samples.
//
// Input per frame: the heel's (or ankle's) forward distance from the pelvis along the walking
// direction in metres (NaN = not visible) and the frame time. Output: whether this frame revealed a
// peak, and its time. No contact refinement here (that needs 0.3 s of look-ahead); the tracker
// learns instead where in the cycle the Zeni peak sits (StrikePhaseEstimator).
#include <cmath>
#include <limits>

namespace aspace::analysis {

class OnlineStrikeDetector {
 public:
  struct Options {
    double min_interval_s = 0.6;   ///< strikes of one foot are at least this far apart
    double min_forward_m = 0.05;   ///< the heel must be at least this far in front of the pelvis
    double min_prominence_m = 0.1; ///< peak height above the lowest point since the previous peak
  };

  OnlineStrikeDetector() = default;
  explicit OnlineStrikeDetector(Options o) : options_(o) {}

  /// One frame. Returns true when the previous frame was a peak; peakTime() then holds its time.
  bool update(double forward_m, double time_s);
  double peakTime() const { return peak_time_; }
  void reset();
  const Options& options() const { return options_; }

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Options options_{};
  double v1_ = kNaN, t1_ = kNaN;  // previous frame
  double v2_ = kNaN, t2_ = kNaN;  // the one before
  double trough_ = std::numeric_limits<double>::infinity();
  double last_peak_ = -std::numeric_limits<double>::infinity();
  double peak_time_ = kNaN;
};

}  // namespace aspace::analysis
