#pragma once
// aspace::analysis — comparison of two performers (paper Section 8, Fig. 9; docs/method.md §8).
// Input: for each performer, one curve per stride over a common synchronised phase grid (U x n,
// posture space: back-projected from the aSpace), all aligned by the same method (key-frame
// synchronisation, linear normalisation or DTW), so methods can be compared on equal terms.
// Output per posture dimension: mean ± SD of each performer, their difference, Welch t and
// two-sided p per phase sample, significance under Benjamini-Hochberg FDR control at alpha across
// the U samples of that dimension, RMS and maximum difference, ranges of motion, and the share
// of the cycle where the difference is significant; dimensions grouped into limbs are ranked by
// RMS difference. Angular dimensions are reported in degrees.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace aspace::analysis {

class StrideComparison {
 public:
  enum class Status { Ok, NotComputed, TooFewStrides, ShapeMismatch, NamesMismatch, NonFinite };
  struct Options {
    double alpha = 0.05;            ///< FDR level per dimension
    std::vector<bool> angular;      ///< per dimension, radians -> degrees; empty = all angular
    std::vector<std::string> limbs; ///< limb of each dimension; empty = each dimension alone
  };
  struct Dimension {
    std::string name, limb;
    bool angular = true;
    Eigen::VectorXd meanA, meanB, sdA, sdB, difference, t, pValue;  ///< U values, output units
    Eigen::Array<bool, Eigen::Dynamic, 1> significant;
    double rmsDifference = 0.0, maxAbsDifference = 0.0, maxDifferencePhase = 0.0;
    double rangeA = 0.0, rangeB = 0.0;  ///< range of motion of the mean curves
    double significantShare = 0.0;      ///< fraction of phase samples significant
  };
  struct Limb {
    std::string name;
    double rmsDifference = 0.0;     ///< sqrt of the mean of its dimensions' squared RMS differences
    double significantShare = 0.0;  ///< mean over its dimensions
  };

  StrideComparison() = default;
  explicit StrideComparison(Options options) : options_(std::move(options)) {}

  StrideComparison& compute(const std::vector<Eigen::MatrixXd>& curvesA,
                            const std::vector<Eigen::MatrixXd>& curvesB,
                            const std::vector<std::string>& dimensionNames);

  Status info() const { return status_; }
  const std::vector<Dimension>& dimensions() const { return dimensions_; }
  /// Limbs by descending RMS difference.
  const std::vector<Limb>& limbRanking() const { return ranking_; }

 private:
  Options options_;
  Status status_ = Status::NotComputed;
  std::vector<Dimension> dimensions_;
  std::vector<Limb> ranking_;
};

}  // namespace aspace::analysis
