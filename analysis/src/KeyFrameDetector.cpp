#include "aspace/analysis/KeyFrameDetector.h"

#include <algorithm>
#include <cmath>

namespace aspace::analysis {

KeyFrameDetector& KeyFrameDetector::compute(const Eigen::VectorXd& d) {
  peaks_.clear();
  const int S = static_cast<int>(d.size());
  if (S < 5) {
    status_ = Status::TooFewSamples;
    return *this;
  }
  if (!d.allFinite()) {
    status_ = Status::NonFinite;
    return *this;
  }
  const double hi = d.maxCoeff(), lo = d.minCoeff(), range = hi - lo;
  if (!(range > 0.0)) {
    status_ = Status::FlatProfile;
    return *this;
  }
  auto at = [&](int i) { return d(((i % S) + S) % S); };
  std::vector<Peak> candidates;
  for (int i = 0; i < S; ++i) {
    // Plateaus: count the first sample of a plateau (strictly above left, not below right).
    if (!(d(i) > at(i - 1) && d(i) >= at(i + 1))) continue;
    // Prominence: walk each way until a strictly higher sample, tracking the minimum.
    double leftMin = d(i), rightMin = d(i);
    bool leftHigher = false, rightHigher = false;
    for (int s = 1; s < S; ++s) {
      const double v = at(i - s);
      if (v > d(i)) { leftHigher = true; break; }
      leftMin = std::min(leftMin, v);
    }
    for (int s = 1; s < S; ++s) {
      const double v = at(i + s);
      if (v > d(i)) { rightHigher = true; break; }
      rightMin = std::min(rightMin, v);
    }
    const double base = (leftHigher || rightHigher) ? std::max(leftMin, rightMin) : lo;
    const double prominence = d(i) - base;
    if (prominence < options_.minProminence * range) continue;
    // Parabolic refinement of the maximum's position.
    const double a = at(i - 1), b = d(i), c = at(i + 1);
    const double denom = a - 2.0 * b + c;
    double offset = denom < 0.0 ? 0.5 * (a - c) / denom : 0.0;
    offset = std::clamp(offset, -0.5, 0.5);
    double p = (static_cast<double>(i) + offset) / static_cast<double>(S);
    p -= std::floor(p);
    candidates.push_back({p, i, d(i), prominence});
  }
  // Separation: greedily keep the highest; drop any within minSeparation (cyclic) of a kept one.
  std::sort(candidates.begin(), candidates.end(),
            [](const Peak& x, const Peak& y) { return x.value != y.value ? x.value > y.value : x.p < y.p; });
  for (const Peak& c : candidates) {
    bool clash = false;
    for (const Peak& k : peaks_) {
      double gap = std::abs(c.p - k.p);
      gap = std::min(gap, 1.0 - gap);
      if (gap < options_.minSeparation) { clash = true; break; }
    }
    if (!clash) peaks_.push_back(c);
  }
  std::sort(peaks_.begin(), peaks_.end(), [](const Peak& x, const Peak& y) { return x.p < y.p; });
  status_ = static_cast<int>(peaks_.size()) >= options_.minKeyFrames ? Status::Ok : Status::TooFewKeyFrames;
  return *this;
}

}  // namespace aspace::analysis
