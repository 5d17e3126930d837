#pragma once
// aspace::analysis — comparison of two performers (paper Section 8, Fig. 9; docs/method.md §8).
// Input: for each performer, one curve per stride over a common synchronised phase grid (U x n,
// posture space: back-projected from the aSpace), all aligned by the same method (key-frame
// synchronisation, linear normalisation or DTW), so methods can be compared on equal terms, and the
// trial each stride came from. Output per posture dimension: mean ± SD over strides of each
// performer, their difference, its offset (mean over the cycle) and shape (RMS once the offset is
// removed; rms² = offset² + shape²), RMS and maximum difference, ranges of motion; limbs ranked by
// RMS, by offset and by shape. Angular dimensions are reported in degrees.
// Inference respects the design: the units are trials (the mean curve of each trial's strides), not
// strides, or walkers (clusters of trials) when the caller keys the curves by walker. With at least minTrials trials per performer: Welch t of the trial means at each sample,
// significance over the whole curve by permutation of the maximum statistic over trials
// (CurvePermutationTest: family-wise error per limb angle, plus one whole-body threshold), and
// percentile intervals of offset, shape, RMS and the difference curve by resampling trials
// (TrialBootstrap). With fewer, the comparison is descriptive and inference() says why; with one
// stride on a side there is no SD band either.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace aspace::analysis {

class StrideComparison {
 public:
  enum class Status { Ok, NotComputed, TooFewStrides, ShapeMismatch, NamesMismatch, NonFinite };
  struct Options {
    double alpha = 0.05;            ///< family-wise error level over each curve
    std::vector<bool> angular;      ///< per dimension, radians -> degrees; empty = all angular
    std::vector<std::string> limbs; ///< limb of each dimension; empty = each dimension alone
    int minTrials = 3;              ///< per performer, for any inference
    int permutations = 2000;        ///< relabellings of the trials (exhaustive when fewer exist)
    int bootstrap = 1000;           ///< trial resamples for the intervals; 0 = none
    std::uint64_t seed = 18;
    /// What the unit keys of compute() stand for, per performer, in the reason text: "trial", or
    /// "walker" when the caller groups a performer's curves by walker (clusters of trials).
    std::string unitA = "trial", unitB = "trial";
  };
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  struct Interval {
    double low = nan, high = nan;
  };
  struct Dimension {
    std::string name, limb;
    bool angular = true;
    Eigen::VectorXd meanA, meanB, sdA, sdB, difference;  ///< U values, output units (sd 0 with one stride)
    Eigen::VectorXd t;                                   ///< Welch t of the trial means; empty when descriptive
    Eigen::VectorXd differenceLow, differenceHigh;       ///< trial-bootstrap interval per sample; empty when descriptive
    Eigen::Array<bool, Eigen::Dynamic, 1> significant;   ///< |t| above the curve's permutation threshold
    double rmsDifference = 0.0, maxAbsDifference = 0.0;
    double maxDifferencePhase = 0.0;    ///< sample index / U of the largest |difference|
    int maxDifferenceSample = 0;
    double offset = 0.0;                ///< mean difference over the cycle (A − B)
    double shapeRms = 0.0;              ///< RMS of the difference minus its offset
    Interval offsetInterval, shapeInterval, rmsInterval;
    double threshold = nan;             ///< critical |t| (permutation, whole curve)
    double pValue = nan;                ///< curve-level p (max statistic)
    double rangeA = 0.0, rangeB = 0.0;  ///< range of motion of the mean curves
    double significantShare = 0.0;      ///< fraction of phase samples significant
  };
  struct Limb {
    std::string name;
    double rmsDifference = 0.0;     ///< sqrt of the mean of its dimensions' squared RMS differences
    double offset = 0.0;            ///< the same of the offsets (so rms² = offset² + shape²)
    double shapeRms = 0.0;          ///< the same of the shape RMS
    double significantShare = 0.0;  ///< mean over its dimensions
  };
  /// What inference was possible, and if none, why.
  struct Inference {
    bool computed = false;
    std::string reason;             ///< empty when computed
    int trialsA = 0, trialsB = 0, stridesA = 0, stridesB = 0;
    bool bands = false;             ///< SD bands (at least 2 strides on each side)
    int permutations = 0;
    bool exhaustive = false;
    int bootstrapResamples = 0;
    double smallestP = nan;         ///< 1 / permutations: the design's floor
    double overallThreshold = nan, overallPValue = nan;  ///< max statistic over every dimension
  };

  StrideComparison() = default;
  explicit StrideComparison(Options options) : options_(std::move(options)) {}

  /// trialsA/B: unit of each curve (any integers; equal = same unit): its trial, or its walker when a
  /// performer holds several walkers (Options::unitA/B say which). Empty = each curve is its own unit
  /// (only right when the curves really are independent units).
  StrideComparison& compute(const std::vector<Eigen::MatrixXd>& curvesA,
                            const std::vector<Eigen::MatrixXd>& curvesB,
                            const std::vector<std::string>& dimensionNames,
                            const std::vector<int>& trialsA = {}, const std::vector<int>& trialsB = {});

  Status info() const { return status_; }
  const std::vector<Dimension>& dimensions() const { return dimensions_; }
  const Inference& inference() const { return inference_; }
  /// Limbs by descending RMS difference.
  const std::vector<Limb>& limbRanking() const { return ranking_; }
  /// Limbs by descending |offset| and by descending shape RMS.
  const std::vector<Limb>& limbRankingByOffset() const { return byOffset_; }
  const std::vector<Limb>& limbRankingByShape() const { return byShape_; }

 private:
  Options options_;
  Status status_ = Status::NotComputed;
  std::vector<Dimension> dimensions_;
  std::vector<Limb> ranking_, byOffset_, byShape_;
  Inference inference_;
};

}  // namespace aspace::analysis
