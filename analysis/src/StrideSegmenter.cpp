#include "aspace/analysis/StrideSegmenter.h"

#include <algorithm>
#include <cmath>

namespace aspace::analysis {

std::vector<StrideSpan> StrideSegmenter::segment(std::vector<double> strikes, double t0, int frames,
                                                 const std::string& source) const {
  std::sort(strikes.begin(), strikes.end());
  std::vector<StrideSpan> out;
  for (size_t i = 0; i + 1 < strikes.size(); ++i) {
    const double a = strikes[i], b = strikes[i + 1];
    const double d = b - a;
    if (d < options_.min_duration_s || d > options_.max_duration_s) continue;
    const int fa = static_cast<int>(std::lround((a - t0) * options_.rate_hz));
    const int fb = static_cast<int>(std::lround((b - t0) * options_.rate_hz));
    if (fa < 0 || fb >= frames || fb <= fa) continue;
    out.push_back({a, b, fa, fb, source});
  }
  return out;
}

}  // namespace aspace::analysis
