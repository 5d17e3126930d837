#include "aspace/analysis/SampleStatistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace aspace::analysis {

double SampleStatistics::percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double x = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (x - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

SampleSummary SampleStatistics::summarise(const std::vector<double>& v, int resamples, std::uint64_t seed) {
  SampleSummary s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  if (s.n > 1) {
    double sq = 0;
    for (double x : v) sq += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(sq / (s.n - 1));
  }
  s.median = median(v);
  if (s.n >= 3 && resamples > 0) {
    // Percentile bootstrap; the index is drawn by hand (std::uniform_int_distribution is not the
    // same sequence on every standard library, this is).
    std::mt19937_64 rng(seed);
    std::vector<double> means(static_cast<std::size_t>(resamples));
    for (double& m : means) {
      double total = 0;
      for (int k = 0; k < s.n; ++k) total += v[static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(s.n))];
      m = total / s.n;
    }
    s.ci_low = percentile(means, 0.025);
    s.ci_high = percentile(means, 0.975);
    s.has_ci = true;
  }
  return s;
}

}  // namespace aspace::analysis
