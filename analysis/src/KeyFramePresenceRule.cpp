#include "aspace/analysis/KeyFramePresenceRule.h"

#include <algorithm>
#include <cmath>

namespace aspace::analysis {

KeyFramePresenceRule& KeyFramePresenceRule::compute(const std::vector<double>& presence) {
  kept_.clear();
  dropped_.clear();
  keptBelow_.clear();
  status_ = Status::NotComputed;
  if (!(options_.minPresence >= 0.0 && options_.minPresence <= 1.0)) {
    status_ = Status::InvalidShare;
    return *this;
  }
  for (double p : presence)
    if (!(p >= 0.0 && p <= 1.0)) {
      status_ = Status::InvalidPresence;
      return *this;
    }
  const int K = static_cast<int>(presence.size());
  std::vector<int> below;
  for (int k = 0; k < K; ++k)
    (presence[static_cast<std::size_t>(k)] >= options_.minPresence ? kept_ : below).push_back(k);
  // Keep back the most present of those below the rule until the p-action has its control points.
  std::stable_sort(below.begin(), below.end(), [&presence](int a, int b) {
    return presence[static_cast<std::size_t>(a)] > presence[static_cast<std::size_t>(b)];
  });
  std::size_t next = 0;
  while (static_cast<int>(kept_.size() + keptBelow_.size()) < options_.minKeyFrames && next < below.size())
    keptBelow_.push_back(below[next++]);
  dropped_.assign(below.begin() + static_cast<std::ptrdiff_t>(next), below.end());
  kept_.insert(kept_.end(), keptBelow_.begin(), keptBelow_.end());
  std::sort(kept_.begin(), kept_.end());
  std::sort(dropped_.begin(), dropped_.end());
  std::sort(keptBelow_.begin(), keptBelow_.end());
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
