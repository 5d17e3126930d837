#include "aspace/analysis/VerticalContactDetector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aspace/analysis/FootStrikeDetector.h"

namespace aspace::analysis {

std::vector<double> VerticalContactDetector::detect(const std::vector<double>& h, double rate_hz, double t0,
                                                    bool heel) const {
  std::vector<double> strikes;
  const int n = static_cast<int>(h.size());
  if (n < 3 || !(rate_hz > 0)) return strikes;
  std::vector<double> sorted;
  for (double x : h)
    if (std::isfinite(x)) sorted.push_back(x);
  if (sorted.size() < 3) return strikes;
  std::sort(sorted.begin(), sorted.end());
  const double floor = sorted[sorted.size() / 20];
  const double top = sorted[sorted.size() * 19 / 20];
  const double range = top - floor;
  if (!(range >= options_.min_range_m)) return strikes;
  const double swing = floor + options_.swing_fraction * range;
  const double rearm = floor + options_.rearm_fraction * range;
  const double band = heel ? options_.heel_band_m : options_.ankle_band_m;
  const int window = std::max(1, static_cast<int>(std::lround(options_.window_s * rate_hz)));
  const int min_window = std::max(1, static_cast<int>(std::lround(options_.min_window_s * rate_hz)));
  bool armed = false;
  for (int f = 1; f < n; ++f) {
    if (!std::isfinite(h[f])) continue;
    if (h[f] > rearm) armed = true;
    if (!armed || !std::isfinite(h[f - 1]) || !(h[f - 1] > swing && h[f] <= swing)) continue;
    armed = false;
    const int end = std::min(n - 1, f + window);
    if (f + min_window > n - 1) break;  // too little of the stance is recorded to know its level
    double lowest = std::numeric_limits<double>::infinity();
    for (int g = f; g <= end; ++g)
      if (std::isfinite(h[g])) lowest = std::min(lowest, h[g]);
    const double level = lowest + band;
    // The first sample within the band, interpolated from the one before (a gap: no strike).
    for (int g = f; g <= end; ++g) {
      if (!std::isfinite(h[g])) break;
      if (h[g] <= level) {
        const double a = h[g - 1], b = h[g];
        const double x = std::isfinite(a) && a > b ? (g - 1) + (a - level) / (a - b) : g;
        strikes.push_back(t0 + x / rate_hz);
        break;
      }
    }
  }
  return strikes;
}

bool VerticalContactDetector::usesHeel(const PostureSequence& s, bool right) {
  return FootStrikeDetector::prefersHeel(s, right);
}

std::vector<double> VerticalContactDetector::detect(const PostureSequence& s, bool right, double t0) const {
  const bool heel = usesHeel(s, right);
  const int col = index(heel ? (right ? Joint::RightHeel : Joint::LeftHeel) : (right ? Joint::RightAnkle : Joint::LeftAnkle));
  std::vector<double> h(s.joints.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t f = 0; f < s.joints.size(); ++f)
    if (s.joints[f].isValid(col)) h[f] = s.joints[f].position(1, col);
  return detect(h, s.rate_hz, t0, heel);
}

}  // namespace aspace::analysis
