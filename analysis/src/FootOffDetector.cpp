#include "aspace/analysis/FootOffDetector.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aspace::analysis {

std::vector<double> FootOffDetector::detect(const Eigen::MatrixX3d& toe, const Eigen::MatrixX3d& pelvis,
                                            const Eigen::Vector3d& up_in, double rate_hz, double t0) const {
  std::vector<double> out;
  const Eigen::Index F = std::min(toe.rows(), pelvis.rows());
  if (F < 3 || !(rate_hz > 0) || !(up_in.norm() > 0)) return out;
  const Eigen::Vector3d up = up_in.normalized();
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * options_.heading_window_s * rate_hz)));
  // Forward distance of the toe from the pelvis; NaN where anything is missing.
  std::vector<double> s(static_cast<std::size_t>(F), std::numeric_limits<double>::quiet_NaN());
  for (Eigen::Index f = 0; f < F; ++f) {
    const Eigen::Index a = std::max<Eigen::Index>(0, f - half), b = std::min<Eigen::Index>(F - 1, f + half);
    if (!pelvis.row(a).allFinite() || !pelvis.row(b).allFinite() || !pelvis.row(f).allFinite() || !toe.row(f).allFinite())
      continue;
    Eigen::Vector3d dir = (pelvis.row(b) - pelvis.row(a)).transpose();
    dir -= dir.dot(up) * up;
    if (!(dir.norm() > 1e-6)) continue;
    s[static_cast<std::size_t>(f)] = (toe.row(f) - pelvis.row(f)).dot(dir.normalized().transpose());
  }
  const int gap = std::max(1, static_cast<int>(std::lround(options_.min_interval_s * rate_hz)));
  double highest = -std::numeric_limits<double>::infinity();  // since the last foot off
  int last = -gap;
  for (Eigen::Index f = 1; f + 1 < F; ++f) {
    const double v = s[static_cast<std::size_t>(f)];
    if (!std::isfinite(v)) continue;
    highest = std::max(highest, v);
    const double prev = s[static_cast<std::size_t>(f - 1)], next = s[static_cast<std::size_t>(f + 1)];
    if (!std::isfinite(prev) || !std::isfinite(next) || !(v <= prev && v < next)) continue;
    // A minimum over the whole interval around it, and a real swing before it.
    bool lowest = true;
    for (Eigen::Index g = std::max<Eigen::Index>(0, f - gap / 2); lowest && g <= std::min<Eigen::Index>(F - 1, f + gap / 2); ++g)
      if (std::isfinite(s[static_cast<std::size_t>(g)]) && s[static_cast<std::size_t>(g)] < v) lowest = false;
    if (!lowest || f - last < gap || highest - v < options_.min_prominence_m) continue;
    const double denom = prev - 2.0 * v + next;
    const double offset = denom > 0 ? std::clamp(0.5 * (prev - next) / denom, -0.5, 0.5) : 0.0;
    out.push_back(t0 + (static_cast<double>(f) + offset) / rate_hz);
    last = static_cast<int>(f);
    highest = -std::numeric_limits<double>::infinity();
  }
  return out;
}

}  // namespace aspace::analysis
