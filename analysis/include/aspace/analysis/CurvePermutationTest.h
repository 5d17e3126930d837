#pragma once
// aspace::analysis — two-sample inference over whole curves by permutation of the maximum statistic
// (Nichols and Holmes 2002; the non-parametric two-sample test of spm1d does the same). The units are
// given as one curve each (U samples x n dimensions), e.g. the mean curve of each trial: units, not
// strides, are what is exchangeable when several strides come from one trial. Per dimension the
// statistic is Welch's t of the unit means at every sample; the labels A/B are permuted over the
// units (every relabelling when there are at most maxPermutations of them, else that many drawn with
// a fixed seed, the observed one included), and the (1 − α) quantile of max_u |t| over permutations
// is the critical value: a sample is significant when |t| exceeds it, which controls the family-wise
// error over the whole curve. The same over every dimension at once gives one whole-body threshold.
// The smallest p a design can give is 1 / permutations (e.g. 3 trials vs 3 trials: 20 relabellings,
// with A and B interchangeable, so p ≥ 0.1: nothing can be significant at 0.05 — as it should be).
// The smaller group's units are relabelled first, so swapping A and B gives the same p and thresholds.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace aspace::analysis {

class CurvePermutationTest {
 public:
  enum class Status { Ok, NotComputed, TooFewUnits, ShapeMismatch, NonFinite };
  struct Options {
    double alpha = 0.05;
    int maxPermutations = 2000;  ///< exhaustive when the number of relabellings is at most this
    std::uint64_t seed = 18;
  };

  CurvePermutationTest() = default;
  explicit CurvePermutationTest(Options options) : options_(options) {}

  /// unitsA, unitsB: one U x n curve per unit; at least 2 units per side.
  CurvePermutationTest& compute(const std::vector<Eigen::MatrixXd>& unitsA, const std::vector<Eigen::MatrixXd>& unitsB);

  Status info() const { return status_; }
  /// U x n: Welch t of the unit means (A − B) at each sample, observed labels.
  const Eigen::MatrixXd& t() const { return t_; }
  /// n: critical |t| per dimension (family-wise over its curve).
  const Eigen::VectorXd& threshold() const { return threshold_; }
  /// n: curve-level p per dimension: share of relabellings whose max |t| reaches the observed one.
  const Eigen::VectorXd& pValue() const { return p_; }
  /// The same over all dimensions together.
  double overallThreshold() const { return overallThreshold_; }
  double overallPValue() const { return overallP_; }
  int permutations() const { return permutations_; }
  bool exhaustive() const { return exhaustive_; }

  /// Welch t per sample and dimension of two groups given their sums and sums of squares.
  static void welch(const Eigen::ArrayXXd& sumA, const Eigen::ArrayXXd& sqA, int nA, const Eigen::ArrayXXd& sumB,
                    const Eigen::ArrayXXd& sqB, int nB, Eigen::ArrayXXd& t);

 private:
  Options options_;
  Status status_ = Status::NotComputed;
  Eigen::MatrixXd t_;
  Eigen::VectorXd threshold_, p_;
  double overallThreshold_ = 0.0, overallP_ = 1.0;
  int permutations_ = 0;
  bool exhaustive_ = false;
};

}  // namespace aspace::analysis
