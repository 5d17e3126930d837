#include "aspace/analysis/OnlineStrikeDetector.h"

#include <algorithm>

namespace aspace::analysis {

void OnlineStrikeDetector::reset() {
  v1_ = t1_ = v2_ = t2_ = kNaN;
  trough_ = std::numeric_limits<double>::infinity();
  last_peak_ = -std::numeric_limits<double>::infinity();
  peak_time_ = kNaN;
}

bool OnlineStrikeDetector::update(double v, double t) {
  bool found = false;
  if (!std::isfinite(v) || !std::isfinite(t)) {
    // A gap breaks the three-sample window; the trough and refractory period survive it.
    v1_ = t1_ = v2_ = t2_ = kNaN;
    return false;
  }
  if (std::isfinite(v1_) && std::isfinite(v2_) && v1_ >= v2_ && v1_ > v && v1_ >= options_.min_forward_m &&
      v1_ - trough_ >= options_.min_prominence_m && t1_ - last_peak_ >= options_.min_interval_s) {
    const double denom = v2_ - 2 * v1_ + v;
    const double offset = denom < 0 ? std::clamp(0.5 * (v2_ - v) / denom, -0.5, 0.5) : 0.0;
    // Sub-frame time: the offset is in frames; use the spacing on the side it points to.
    peak_time_ = t1_ + offset * (offset >= 0 ? t - t1_ : t1_ - t2_);
    last_peak_ = peak_time_;
    trough_ = v1_;
    found = true;
  }
  trough_ = std::min(trough_, v);
  v2_ = v1_;
  t2_ = t1_;
  v1_ = v;
  t1_ = t;
  return found;
}

}  // namespace aspace::analysis
