#include "aspace/analysis/CurvePermutationTest.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace aspace::analysis {
namespace {

// splitmix64: a small fixed generator, so the relabellings are the same with every standard library.
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// Order statistic k = ceil((1 − α) P) (1-based) of the permutation maxima: P(max > it) ≤ α.
double criticalValue(std::vector<double> maxima, double alpha) {
  const int P = static_cast<int>(maxima.size());
  int k = static_cast<int>(std::ceil((1.0 - alpha) * P - 1e-9));
  k = std::clamp(k, 1, P);
  std::nth_element(maxima.begin(), maxima.begin() + (k - 1), maxima.end());
  return maxima[static_cast<std::size_t>(k - 1)];
}

}  // namespace

// Welch t of one sample from the groups' sums and sums of squares. Equal means with no spread: no
// evidence either way (t = 0), not a division by zero.
inline double welchT(double sumA, double sqA, int nA, double sumB, double sqB, int nB) {
  const double meanA = sumA / nA, meanB = sumB / nB;
  const double varA = std::max((sqA - sumA * meanA) / (nA - 1), 0.0);
  const double varB = std::max((sqB - sumB * meanB) / (nB - 1), 0.0);
  const double se = std::sqrt(varA / nA + varB / nB);
  return se > 0 ? (meanA - meanB) / std::max(se, 1e-300) : 0.0;
}

void CurvePermutationTest::welch(const Eigen::ArrayXXd& sumA, const Eigen::ArrayXXd& sqA, int nA,
                                 const Eigen::ArrayXXd& sumB, const Eigen::ArrayXXd& sqB, int nB, Eigen::ArrayXXd& t) {
  t.resize(sumA.rows(), sumA.cols());
  for (Eigen::Index i = 0; i < t.size(); ++i) t(i) = welchT(sumA(i), sqA(i), nA, sumB(i), sqB(i), nB);
}

CurvePermutationTest& CurvePermutationTest::compute(const std::vector<Eigen::MatrixXd>& unitsA,
                                                    const std::vector<Eigen::MatrixXd>& unitsB) {
  status_ = Status::NotComputed;
  // The smaller group goes first, so swapping A and B draws the same relabellings (t changes sign only).
  if (unitsA.size() > unitsB.size()) {
    compute(unitsB, unitsA);
    t_ = -t_;
    return *this;
  }
  const int nA = static_cast<int>(unitsA.size()), nB = static_cast<int>(unitsB.size()), N = nA + nB;
  if (nA < 2 || nB < 2) {
    status_ = Status::TooFewUnits;
    return *this;
  }
  const Eigen::Index U = unitsA[0].rows(), n = unitsA[0].cols();
  std::vector<const Eigen::MatrixXd*> units;
  for (const auto& u : unitsA) units.push_back(&u);
  for (const auto& u : unitsB) units.push_back(&u);
  for (const auto* u : units) {
    if (u->rows() != U || u->cols() != n || U == 0 || n == 0) {
      status_ = Status::ShapeMismatch;
      return *this;
    }
    if (!u->allFinite()) {
      status_ = Status::NonFinite;
      return *this;
    }
  }
  // Squares once, not per relabelling; every buffer is allocated here, none in the loop (2000
  // relabellings of 100 x 37 curves: the comparison's largest cost).
  std::vector<Eigen::ArrayXXd> squares;
  squares.reserve(units.size());
  Eigen::ArrayXXd total = Eigen::ArrayXXd::Zero(U, n), totalSq = Eigen::ArrayXXd::Zero(U, n);
  for (const auto* u : units) {
    squares.push_back(u->array().square());
    total += u->array();
    totalSq += squares.back();
  }
  Eigen::ArrayXXd sumA(U, n), sqA(U, n), t(U, n);
  const double expected = std::min<double>(binomial(N, nA), options_.maxPermutations);
  // Max |t| per dimension (and overall) of one labelling; `inA` holds the N labels.
  std::vector<std::vector<double>> maxima(static_cast<std::size_t>(n));
  for (auto& m : maxima) m.reserve(static_cast<std::size_t>(expected));
  std::vector<double> overall;
  overall.reserve(static_cast<std::size_t>(expected));
  auto evaluate = [&](const std::vector<char>& inA, bool observed) {
    sumA.setZero();
    sqA.setZero();
    for (int i = 0; i < N; ++i)
      if (inA[static_cast<std::size_t>(i)]) {
        sumA += units[static_cast<std::size_t>(i)]->array();
        sqA += squares[static_cast<std::size_t>(i)];
      }
    double all = 0.0;
    for (Eigen::Index d = 0; d < n; ++d) {
      // A plain loop over one column the compiler vectorises (-O3 for this file; IEEE division and
      // square root, no contraction: the same t as element by element), then its maximum |t|.
      const double* sa = sumA.col(d).data();
      const double* qa = sqA.col(d).data();
      const double* st = total.col(d).data();
      const double* qt = totalSq.col(d).data();
      double* tc = t.col(d).data();
      for (Eigen::Index u = 0; u < U; ++u) tc[u] = welchT(sa[u], qa[u], nA, st[u] - sa[u], qt[u] - qa[u], nB);
      double top = 0.0;
      for (Eigen::Index u = 0; u < U; ++u) top = std::max(top, std::abs(tc[u]));
      maxima[static_cast<std::size_t>(d)].push_back(top);
      all = std::max(all, top);
    }
    if (observed) t_ = t.matrix();
    overall.push_back(all);
  };

  std::vector<char> labels(static_cast<std::size_t>(N), 0);
  std::fill(labels.begin(), labels.begin() + nA, 1);
  evaluate(labels, true);
  const double count = binomial(N, nA);
  exhaustive_ = count <= options_.maxPermutations;
  if (exhaustive_) {
    // Every other choice of nA units out of N (prev_permutation walks the 1/0 patterns in order).
    std::vector<char> pattern = labels;
    while (std::prev_permutation(pattern.begin(), pattern.end())) evaluate(pattern, false);
  } else {
    SplitMix rng{options_.seed};
    std::vector<int> index(static_cast<std::size_t>(N));
    std::vector<char> drawn(static_cast<std::size_t>(N));
    for (int p = 1; p < options_.maxPermutations; ++p) {
      std::iota(index.begin(), index.end(), 0);
      for (int i = 0; i < nA; ++i) std::swap(index[static_cast<std::size_t>(i)], index[static_cast<std::size_t>(i + rng.below(N - i))]);
      std::fill(drawn.begin(), drawn.end(), 0);
      for (int i = 0; i < nA; ++i) drawn[static_cast<std::size_t>(index[static_cast<std::size_t>(i)])] = 1;
      evaluate(drawn, false);
    }
  }
  permutations_ = static_cast<int>(overall.size());
  threshold_.resize(n);
  p_.resize(n);
  for (Eigen::Index d = 0; d < n; ++d) {
    const auto& m = maxima[static_cast<std::size_t>(d)];
    threshold_(d) = criticalValue(m, options_.alpha);
    // Ties within rounding count as reaching the observed value.
    const double observed = m.front() * (1.0 - 1e-12);
    p_(d) = static_cast<double>(std::count_if(m.begin(), m.end(), [&](double v) { return v >= observed; })) / permutations_;
  }
  overallThreshold_ = criticalValue(overall, options_.alpha);
  const double observed = overall.front() * (1.0 - 1e-12);
  overallP_ = static_cast<double>(std::count_if(overall.begin(), overall.end(), [&](double v) { return v >= observed; })) /
              permutations_;
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
