#include "aspace/analysis/CurvePermutationTest.h"

#include "aspace/analysis/SplitMix64.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace aspace::analysis {
namespace {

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

namespace {

// Scores labellings of the pooled units: the Welch t of every sample and its maximum |t| per dimension
// (and overall), appended to `maxima` / `overall`. Squares are taken once, not per relabelling; every
// buffer is allocated here, none per labelling (2000 relabellings of 100 x 37 curves: the comparison's
// largest cost).
class CptLabellingScorer {
 public:
  CptLabellingScorer(std::vector<const Eigen::MatrixXd*> units, int nA, double expected)
      : units_(std::move(units)), nA_(nA), nB_(static_cast<int>(units_.size()) - nA) {
    const Eigen::Index U = units_[0]->rows(), n = units_[0]->cols();
    squares_.reserve(units_.size());
    total_ = Eigen::ArrayXXd::Zero(U, n);
    totalSq_ = Eigen::ArrayXXd::Zero(U, n);
    for (const auto* u : units_) {
      squares_.push_back(u->array().square());
      total_ += u->array();
      totalSq_ += squares_.back();
    }
    sumA_.resize(U, n);
    sqA_.resize(U, n);
    t.resize(U, n);
    maxima.resize(static_cast<std::size_t>(n));
    for (auto& m : maxima) m.reserve(static_cast<std::size_t>(expected));
    overall.reserve(static_cast<std::size_t>(expected));
  }

  // `inA` holds the N labels (1: group A).
  void score(const std::vector<char>& inA) {
    const int N = static_cast<int>(units_.size());
    const Eigen::Index U = t.rows(), n = t.cols();
    sumA_.setZero();
    sqA_.setZero();
    for (int i = 0; i < N; ++i)
      if (inA[static_cast<std::size_t>(i)]) {
        sumA_ += units_[static_cast<std::size_t>(i)]->array();
        sqA_ += squares_[static_cast<std::size_t>(i)];
      }
    double all = 0.0;
    for (Eigen::Index d = 0; d < n; ++d) {
      // A plain loop over one column the compiler vectorises (-O3 for this file; IEEE division and
      // square root, no contraction: the same t as element by element), then its maximum |t|.
      const double* sa = sumA_.col(d).data();
      const double* qa = sqA_.col(d).data();
      const double* st = total_.col(d).data();
      const double* qt = totalSq_.col(d).data();
      double* tc = t.col(d).data();
      for (Eigen::Index u = 0; u < U; ++u) tc[u] = welchT(sa[u], qa[u], nA_, st[u] - sa[u], qt[u] - qa[u], nB_);
      double top = 0.0;
      for (Eigen::Index u = 0; u < U; ++u) top = std::max(top, std::abs(tc[u]));
      maxima[static_cast<std::size_t>(d)].push_back(top);
      all = std::max(all, top);
    }
    overall.push_back(all);
  }

  Eigen::ArrayXXd t;                         // the last labelling's t
  std::vector<std::vector<double>> maxima;   // per dimension, one per labelling (the observed first)
  std::vector<double> overall;

 private:
  std::vector<const Eigen::MatrixXd*> units_;
  int nA_, nB_;
  std::vector<Eigen::ArrayXXd> squares_;
  Eigen::ArrayXXd total_, totalSq_, sumA_, sqA_;
};

// Every other choice of nA units out of N (prev_permutation walks the 1/0 patterns in order).
void cptScoreEveryLabelling(std::vector<char> pattern, CptLabellingScorer& scorer) {
  while (std::prev_permutation(pattern.begin(), pattern.end())) scorer.score(pattern);
}

// `count - 1` random choices of nA units out of N (partial Fisher-Yates with the fixed generator).
void cptScoreRandomLabellings(int N, int nA, int count, std::uint64_t seed, CptLabellingScorer& scorer) {
  SplitMix64 rng{seed};
  std::vector<int> index(static_cast<std::size_t>(N));
  std::vector<char> drawn(static_cast<std::size_t>(N));
  for (int p = 1; p < count; ++p) {
    std::iota(index.begin(), index.end(), 0);
    for (int i = 0; i < nA; ++i) std::swap(index[static_cast<std::size_t>(i)], index[static_cast<std::size_t>(i + static_cast<int>(rng.below(static_cast<std::uint64_t>(N - i))))]);
    std::fill(drawn.begin(), drawn.end(), 0);
    for (int i = 0; i < nA; ++i) drawn[static_cast<std::size_t>(index[static_cast<std::size_t>(i)])] = 1;
    scorer.score(drawn);
  }
}

// Share of labellings whose maximum reaches the observed one (the first); ties within rounding count.
double cptShareReaching(const std::vector<double>& maxima) {
  const double observed = maxima.front() * (1.0 - 1e-12);
  return static_cast<double>(std::count_if(maxima.begin(), maxima.end(), [&](double v) { return v >= observed; })) /
         static_cast<double>(maxima.size());
}

}  // namespace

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
  const double count = binomial(N, nA);
  CptLabellingScorer scorer(std::move(units), nA, std::min<double>(count, options_.maxPermutations));
  std::vector<char> labels(static_cast<std::size_t>(N), 0);
  std::fill(labels.begin(), labels.begin() + nA, 1);
  scorer.score(labels);
  t_ = scorer.t.matrix();
  exhaustive_ = count <= options_.maxPermutations;
  if (exhaustive_) cptScoreEveryLabelling(labels, scorer);
  else cptScoreRandomLabellings(N, nA, options_.maxPermutations, options_.seed, scorer);

  permutations_ = static_cast<int>(scorer.overall.size());
  threshold_.resize(n);
  p_.resize(n);
  for (Eigen::Index d = 0; d < n; ++d) {
    const auto& m = scorer.maxima[static_cast<std::size_t>(d)];
    threshold_(d) = criticalValue(m, options_.alpha);
    p_(d) = cptShareReaching(m);
  }
  overallThreshold_ = criticalValue(scorer.overall, options_.alpha);
  overallP_ = cptShareReaching(scorer.overall);
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
