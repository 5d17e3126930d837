#include "aspace/analysis/PhaseAccuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aspace::analysis {

PhaseAccuracyResult PhaseAccuracy::compute(const PhaseAccuracyInput& in, double miss_window_s) {
  PhaseAccuracyResult r;
  const auto& strikes = in.annotated_strikes_s;
  // Phase error over frames inside annotated strides.
  double sum_sq = 0;
  size_t s = 0;
  const size_t frames = std::min(in.frame_time_s.size(), in.frame_phase.size());
  for (size_t f = 0; f < frames && strikes.size() >= 2; ++f) {
    const double t = in.frame_time_s[f];
    while (s + 1 < strikes.size() && t >= strikes[s + 1]) ++s;
    if (s + 1 >= strikes.size() || t < strikes[s]) continue;
    const double truth = (t - strikes[s]) / (strikes[s + 1] - strikes[s]);
    double d = std::fabs(in.frame_phase[f] - truth);
    d = std::fmod(d, 1.0);
    d = std::min(d, 1.0 - d);
    sum_sq += d * d;
    ++r.frames_scored;
  }
  if (r.frames_scored > 0) r.phase_rmse_pct = 100.0 * std::sqrt(sum_sq / r.frames_scored);

  // Stride starts: every annotated strike that lies within the tracked time span.
  const double t_begin = in.frame_time_s.empty() ? 0 : in.frame_time_s.front();
  const double t_end = in.frame_time_s.empty() ? 0 : in.frame_time_s.back();
  std::vector<double> errors;
  for (double strike : strikes) {
    if (strike < t_begin || strike > t_end) continue;
    ++r.annotated_strikes;
    double best = std::numeric_limits<double>::infinity();
    for (double c : in.completion_times_s) best = std::min(best, std::fabs(c - strike));
    if (best > miss_window_s) ++r.missed_strides;
    if (std::isfinite(best)) errors.push_back(best);
  }
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    const size_t n = errors.size();
    const double median = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
    r.stride_start_error_ms = 1000.0 * median;
  }
  if (in.acquired_s >= 0) r.acquire_s = in.acquired_s - in.first_frame_s;
  for (size_t i = 1; i < in.keyframe_sequence.size() && in.keyframe_count > 0; ++i)
    if (in.keyframe_sequence[i] != (in.keyframe_sequence[i - 1] + 1) % in.keyframe_count) ++r.keyframe_order_errors;
  return r;
}

}  // namespace aspace::analysis
