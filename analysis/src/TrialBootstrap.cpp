#include "aspace/analysis/TrialBootstrap.h"

#include "aspace/analysis/SplitMix64.h"

#include <algorithm>
#include <cmath>

namespace aspace::analysis {
namespace {

// Percentile with linear interpolation between order statistics i and i + 1. Only those two are
// placed (nth_element, then the smallest above), not the whole vector sorted: the same values as a
// sort gives, at a fraction of the cost (the intervals sort 3700 columns of 1000 resamples).
double percentile(std::vector<double>& v, double q) {
  const double x = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(i);
  std::nth_element(v.begin(), at, v.end());
  const double vi = *at;
  const double vj = j == i ? vi : *std::min_element(at + 1, v.end());
  return vi + (x - static_cast<double>(i)) * (vj - vi);
}

}  // namespace

TrialBootstrap::Effect TrialBootstrap::effect(const Eigen::Ref<const Eigen::VectorXd>& difference) {
  Effect e;
  if (difference.size() == 0) return e;
  e.offset = difference.mean();
  e.rms = std::sqrt(difference.squaredNorm() / static_cast<double>(difference.size()));
  // rms² = offset² + shape²: the shape part is what is left once the constant offset is removed.
  e.shapeRms = std::sqrt((difference.array() - e.offset).square().mean());
  return e;
}

TrialBootstrap& TrialBootstrap::compute(const std::vector<Eigen::MatrixXd>& trialsA, const std::vector<int>& countsA,
                                        const std::vector<Eigen::MatrixXd>& trialsB, const std::vector<int>& countsB) {
  status_ = Status::NotComputed;
  if (trialsA.empty() || trialsB.empty() || options_.resamples < 2) {
    status_ = Status::TooFewTrials;
    return *this;
  }
  const Eigen::Index U = trialsA[0].rows(), n = trialsA[0].cols();
  if (countsA.size() != trialsA.size() || countsB.size() != trialsB.size()) {
    status_ = Status::ShapeMismatch;
    return *this;
  }
  for (const auto* set : {&trialsA, &trialsB})
    for (const auto& m : *set)
      if (m.rows() != U || m.cols() != n) {
        status_ = Status::ShapeMismatch;
        return *this;
      }
  const int B = options_.resamples;
  // Draws first, as weights (stride count x times drawn, normalised), the same for every dimension,
  // so all intervals belong to one set of resamples; the means are then one product per dimension.
  SplitMix64 rng{options_.seed};
  auto weights = [&](const std::vector<int>& counts) {
    const int T = static_cast<int>(counts.size());
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(T, B);
    for (int b = 0; b < B; ++b) {
      for (int i = 0; i < T; ++i) {
        const int j = static_cast<int>(rng.below(static_cast<std::uint64_t>(T)));
        w(j, b) += counts[static_cast<std::size_t>(j)];
      }
      const double total = w.col(b).sum();
      if (total > 0) w.col(b) /= total;
    }
    return w;
  };
  const Eigen::MatrixXd wA = weights(countsA), wB = weights(countsB);
  auto column = [&](const std::vector<Eigen::MatrixXd>& trials, Eigen::Index d) {
    Eigen::MatrixXd x(U, static_cast<Eigen::Index>(trials.size()));
    for (std::size_t j = 0; j < trials.size(); ++j) x.col(static_cast<Eigen::Index>(j)) = trials[j].col(d);
    return x;
  };
  const double lo = 0.5 * (1.0 - options_.level), hi = 1.0 - lo;
  offsetLow_.resize(n); offsetHigh_.resize(n); shapeLow_.resize(n); shapeHigh_.resize(n); rmsLow_.resize(n); rmsHigh_.resize(n);
  differenceLow_.resize(U, n);
  differenceHigh_.resize(U, n);
  std::vector<double> offsets(static_cast<std::size_t>(B)), shapes(static_cast<std::size_t>(B)), rmss(static_cast<std::size_t>(B));
  std::vector<double> values(static_cast<std::size_t>(B));
  for (Eigen::Index d = 0; d < n; ++d) {
    const Eigen::MatrixXd diffs = column(trialsA, d) * wA - column(trialsB, d) * wB;  // U x B
    for (int b = 0; b < B; ++b) {
      const Effect e = effect(diffs.col(b));
      offsets[static_cast<std::size_t>(b)] = e.offset;
      shapes[static_cast<std::size_t>(b)] = e.shapeRms;
      rmss[static_cast<std::size_t>(b)] = e.rms;
    }
    offsetLow_(d) = percentile(offsets, lo);
    offsetHigh_(d) = percentile(offsets, hi);
    shapeLow_(d) = percentile(shapes, lo);
    shapeHigh_(d) = percentile(shapes, hi);
    rmsLow_(d) = percentile(rmss, lo);
    rmsHigh_(d) = percentile(rmss, hi);
    for (Eigen::Index u = 0; u < U; ++u) {
      for (int b = 0; b < B; ++b) values[static_cast<std::size_t>(b)] = diffs(u, b);
      differenceLow_(u, d) = percentile(values, lo);
      differenceHigh_(u, d) = percentile(values, hi);
    }
  }
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
