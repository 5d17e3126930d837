#pragma once
// aspace::analysis — summaries of a small sample (per-stride errors of one walker, docs/accuracy.md):
// mean, SD, median, percentiles and a bootstrap confidence interval of the mean. Deterministic: the
// bootstrap draws from a fixed-seed generator, so a report reruns to the same numbers.
#include <cstdint>
#include <vector>

namespace aspace::analysis {

struct SampleSummary {
  int n = 0;
  double mean = 0, sd = 0;              ///< sd: sample SD (n − 1); 0 when n < 2
  double median = 0;
  double ci_low = 0, ci_high = 0;       ///< bootstrap 95 % CI of the mean; only when has_ci
  bool has_ci = false;                  ///< n >= 3
};

class SampleStatistics {
 public:
  /// Linear interpolation between order statistics (p in [0, 1]); NaN for an empty sample.
  static double percentile(std::vector<double> values, double p);
  static double median(const std::vector<double>& values) { return percentile(values, 0.5); }
  /// Mean, SD, median and, when n >= 3, the percentile bootstrap 95 % CI of the mean over
  /// `resamples` resamples drawn with a fixed seed.
  static SampleSummary summarise(const std::vector<double>& values, int resamples = 2000, std::uint64_t seed = 12);
};

}  // namespace aspace::analysis
