#include "aspace/analysis/FootStrikeDetector.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aspace::analysis {

std::vector<double> FootStrikeDetector::detect(const PostureSequence& s, bool right, double t0) const {
  const int n = static_cast<int>(s.joints.size());
  std::vector<double> strikes;
  if (n < 3 || s.rate_hz <= 0.0) return strikes;
  const Joint heel = right ? Joint::RightHeel : Joint::LeftHeel;
  const Joint ankle = right ? Joint::RightAnkle : Joint::LeftAnkle;
  const int col = index(prefersHeel(s, right) ? heel : ankle);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> z(static_cast<size_t>(n), nan), y(static_cast<size_t>(n), nan);
  for (int f = 0; f < n; ++f) {
    const JointFrame& j = s.joints[static_cast<size_t>(f)];
    if (j.isValid(col) && j.isValid(Joint::Pelvis) && std::isfinite(j.position(2, col))) {
      z[static_cast<size_t>(f)] = j.position(2, col);  // pelvis is at z = 0 after normalisation
      y[static_cast<size_t>(f)] = j.position(1, col);
    }
  }
  // Contact refinement: the heel is farthest forward slightly before it lands (terminal swing
  // retraction), so move from the Zeni peak to the first time the heel comes within
  // contact_height_m of its lowest height over the following contact_window_s.
  const int window = std::max(1, static_cast<int>(std::lround(options_.contact_window_s * s.rate_hz)));
  auto refine = [&](double peak) {
    if (options_.contact_height_m <= 0.0) return peak;
    const int f0 = static_cast<int>(std::floor(peak));
    double lowest = std::numeric_limits<double>::infinity();
    for (int g = f0; g <= std::min(n - 1, f0 + window); ++g)
      if (!std::isnan(y[static_cast<size_t>(g)])) lowest = std::min(lowest, y[static_cast<size_t>(g)]);
    if (!std::isfinite(lowest)) return peak;
    const double level = lowest + options_.contact_height_m;
    for (int g = f0; g < std::min(n - 1, f0 + window); ++g) {
      const double a = y[static_cast<size_t>(g)], b = y[static_cast<size_t>(g + 1)];
      if (std::isnan(a) || std::isnan(b)) return peak;  // a gap: keep the Zeni estimate
      if (a <= level) return std::max(peak, static_cast<double>(g));
      if (b <= level) return std::max(peak, g + (a - level) / (a - b));
    }
    return peak;
  };
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * options_.min_interval_s * s.rate_hz)));
  double trough = std::numeric_limits<double>::infinity();
  int last_peak = -1'000'000;
  for (int f = 0; f < n; ++f) {
    const double v = z[static_cast<size_t>(f)];
    if (std::isnan(v)) continue;
    trough = std::min(trough, v);
    if (f == 0 || f == n - 1) continue;
    const double vp = z[static_cast<size_t>(f - 1)], vn = z[static_cast<size_t>(f + 1)];
    if (std::isnan(vp) || std::isnan(vn) || !(v >= vp && v > vn)) continue;
    // Local maximum over the whole +-half window (missing samples do not count against it).
    bool is_max = true;
    for (int g = std::max(0, f - half); g <= std::min(n - 1, f + half) && is_max; ++g)
      if (z[static_cast<size_t>(g)] > v) is_max = false;
    if (!is_max || v < options_.min_forward_m || v - trough < options_.min_prominence_m) continue;
    if (f - last_peak < 2 * half) continue;
    const double denom = vp - 2 * v + vn;
    const double offset = denom < 0 ? std::clamp(0.5 * (vp - vn) / denom, -0.5, 0.5) : 0.0;
    strikes.push_back(t0 + refine(f + offset) / s.rate_hz);
    last_peak = f;
    trough = v;
  }
  return strikes;
}

bool FootStrikeDetector::prefersHeel(const PostureSequence& s, bool right) {
  const Joint heel = right ? Joint::RightHeel : Joint::LeftHeel;
  const Joint ankle = right ? Joint::RightAnkle : Joint::LeftAnkle;
  int heel_frames = 0, ankle_frames = 0;
  for (const auto& j : s.joints) {
    heel_frames += j.isValid(heel) && j.isValid(Joint::Pelvis);
    ankle_frames += j.isValid(ankle) && j.isValid(Joint::Pelvis);
  }
  return heel_frames >= ankle_frames / 2 && heel_frames > 0;
}

std::vector<FootStrike> FootStrikeDetector::detectAll(const PostureSequence& s, double t0) const {
  std::vector<FootStrike> out;
  for (bool right : {false, true})
    for (double t : detect(s, right, t0)) out.push_back({t, right});
  std::sort(out.begin(), out.end(), [](const FootStrike& a, const FootStrike& b) { return a.time_s < b.time_s; });
  return out;
}

}  // namespace aspace::analysis
