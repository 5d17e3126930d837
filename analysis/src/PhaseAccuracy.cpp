#include "aspace/analysis/PhaseAccuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "aspace/analysis/SampleStatistics.h"

namespace aspace::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kGapFactor = 1.6;  // a truth stride this much longer than the median hides a missed strike

bool insideAny(double t, const std::vector<std::pair<double, double>>& spans, double margin) {
  for (const auto& [a, b] : spans)
    if (t > a + margin && t < b - margin) return true;
  return false;
}
}  // namespace

std::vector<std::pair<double, double>> PhaseAccuracy::truthGaps(const std::vector<double>& s) {
  std::vector<std::pair<double, double>> gaps;
  if (s.size() < 3) return gaps;  // one stride: nothing to compare it with
  std::vector<double> lengths;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) lengths.push_back(s[k + 1] - s[k]);
  const double median = SampleStatistics::median(lengths);
  for (std::size_t k = 0; k + 1 < s.size(); ++k)
    if (s[k + 1] - s[k] > kGapFactor * median) gaps.emplace_back(s[k], s[k + 1]);
  return gaps;
}

double PhaseAccuracy::truthPhase(const std::vector<double>& s, double t) {
  const std::size_t n = s.size();
  if (n < 2 || !std::isfinite(t)) return kNaN;
  const auto gaps = truthGaps(s);
  auto is_gap = [&](std::size_t k) {
    for (const auto& g : gaps)
      if (g.first == s[k] && g.second == s[k + 1]) return true;
    return false;
  };
  if (t < s[0]) {
    const double d = s[1] - s[0];
    if (is_gap(0) || t < s[0] - d) return kNaN;
    return 1.0 + (t - s[0]) / d;  // the stride before the first strike, as long as the first one
  }
  if (t >= s[n - 1]) {
    const double d = s[n - 1] - s[n - 2];
    if (is_gap(n - 2) || t >= s[n - 1] + d) return kNaN;
    return (t - s[n - 1]) / d;
  }
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), t) - s.begin()) - 1;
  if (is_gap(k)) return kNaN;
  return (t - s[k]) / (s[k + 1] - s[k]);
}

EventMatch EventMatch::match(const std::vector<double>& truth, const std::vector<double>& detected, double window_s,
                             double from_s, double to_s, const std::vector<std::pair<double, double>>& ignore) {
  EventMatch m;
  std::vector<std::size_t> considered;
  for (std::size_t i = 0; i < truth.size(); ++i)
    if (truth[i] >= from_s && truth[i] <= to_s) considered.push_back(i);
  m.truth = static_cast<int>(considered.size());
  // Nearest pairs first, each truth event and each detection used once.
  struct Pair {
    double distance;
    std::size_t truth, detection;
  };
  std::vector<Pair> pairs;
  for (std::size_t c = 0; c < considered.size(); ++c)
    for (std::size_t j = 0; j < detected.size(); ++j) {
      const double d = std::fabs(detected[j] - truth[considered[c]]);
      if (d <= window_s) pairs.push_back({d, c, j});
    }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.distance < b.distance; });
  std::vector<double> error(considered.size(), kNaN);
  std::vector<char> used(detected.size(), 0);
  for (const Pair& p : pairs) {
    if (!std::isnan(error[p.truth]) || used[p.detection]) continue;
    error[p.truth] = detected[p.detection] - truth[considered[p.truth]];
    used[p.detection] = 1;
  }
  for (double e : error) {
    if (std::isnan(e)) ++m.missed;
    else m.errors_s.push_back(e);
  }
  if (!considered.empty()) {
    const double lo = std::max(from_s, truth[considered.front()] - window_s);
    const double hi = truth[considered.back()] + window_s;
    for (std::size_t j = 0; j < detected.size(); ++j)
      if (!used[j] && detected[j] >= lo && detected[j] <= hi && !insideAny(detected[j], ignore, window_s)) ++m.extra;
  }
  return m;
}

PhaseAccuracyResult PhaseAccuracy::compute(const PhaseAccuracyInput& in, double miss_window_s) {
  PhaseAccuracyResult r;
  const auto& strikes = in.truth_strikes_s;
  const auto gaps = truthGaps(strikes);
  for (std::size_t k = 0; k + 1 < strikes.size(); ++k) {
    bool gap = false;
    for (const auto& g : gaps) gap = gap || (g.first == strikes[k] && g.second == strikes[k + 1]);
    r.truth_strides += !gap;
  }
  if (in.acquired_s >= 0) r.acquire_s = in.acquired_s - in.first_frame_s;
  for (size_t i = 1; i < in.keyframe_sequence.size() && in.keyframe_count > 0; ++i)
    if (in.keyframe_sequence[i] != (in.keyframe_sequence[i - 1] + 1) % in.keyframe_count) ++r.keyframe_order_errors;

  if (strikes.size() < 2) {
    r.unscored_reason = strikes.empty() ? "no truth strikes" : "one truth strike (a stride needs two)";
    return r;
  }
  if (in.acquired_s < 0) {
    r.unscored_reason = "the tracker never locked";
    return r;
  }
  // Phase error over every frame from the first lock that has a truth phase.
  const size_t frames = std::min(in.frame_time_s.size(), in.frame_phase.size());
  double sum_sq = 0;
  std::vector<double> stride_sq(strikes.size(), 0.0);
  std::vector<int> stride_frames(strikes.size(), 0);
  for (size_t f = 0; f < frames; ++f) {
    const double t = in.frame_time_s[f];
    if (t < in.acquired_s) continue;
    const double truth = truthPhase(strikes, t);
    if (std::isnan(truth)) continue;
    double d = std::fabs(in.frame_phase[f] - truth);
    d = std::fmod(d, 1.0);
    d = std::min(d, 1.0 - d);
    sum_sq += d * d;
    ++r.frames_scored;
    if (t >= strikes.front() && t < strikes.back()) {
      const std::size_t k = static_cast<std::size_t>(std::upper_bound(strikes.begin(), strikes.end(), t) - strikes.begin()) - 1;
      stride_sq[k] += d * d;
      ++stride_frames[k];
    }
  }
  if (r.frames_scored > 0) {
    r.phase_rmse_pct = 100.0 * std::sqrt(sum_sq / r.frames_scored);
  } else {
    r.unscored_reason = "no frame after the first lock lies within the truth's strides";
  }
  for (std::size_t k = 0; k < strikes.size(); ++k)
    if (stride_frames[k] > 0) r.stride_phase_rmse_pct.push_back(100.0 * std::sqrt(stride_sq[k] / stride_frames[k]));

  // Stride starts: truth strikes after the first lock (the tracker reports none before it), up to
  // a little before the last frame (a completion may come just after its strike).
  const double t_end = frames > 0 ? in.frame_time_s[frames - 1] : 0.0;
  const EventMatch m =
      EventMatch::match(strikes, in.completion_times_s, miss_window_s, in.acquired_s, t_end - 0.5 * miss_window_s, gaps);
  r.annotated_strikes = m.truth;
  r.missed_strides = m.missed;
  r.extra_strides = m.extra;
  std::vector<double> magnitude;
  for (double e : m.errors_s) {
    r.stride_start_errors_ms.push_back(1000.0 * e);
    magnitude.push_back(1000.0 * std::fabs(e));
  }
  if (!magnitude.empty()) {
    r.stride_start_error_ms = SampleStatistics::median(magnitude);
    r.stride_start_p95_ms = SampleStatistics::percentile(magnitude, 0.95);
    r.stride_start_bias_ms = SampleStatistics::median(r.stride_start_errors_ms);
  }
  return r;
}

}  // namespace aspace::analysis
