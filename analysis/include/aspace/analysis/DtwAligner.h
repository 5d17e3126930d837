#pragma once
// aspace::analysis — baseline alignment: dynamic time warping of a query curve (e.g. a linearly
// normalised stride) against a reference (e.g. the mean stride), squared Euclidean local cost
// (optionally weighted per dimension), restricted to a Sakoe-Chiba band around the scaled
// diagonal. Endpoints are fixed (both curves start and end at a foot strike).
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace aspace::analysis {

class DtwAligner {
 public:
  enum class Status { Ok, NotComputed, EmptyInput, DimensionMismatch, NonFinite };
  struct Options {
    double band = 0.1;  ///< half-width as a fraction of the longer curve (at least 1 sample)
  };

  DtwAligner() = default;
  explicit DtwAligner(Options options) : options_(options) {}

  /// reference: R x d, query: Q x d; weights: d values or empty (all 1).
  DtwAligner& compute(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& query,
                      const Eigen::VectorXd& weights = Eigen::VectorXd());

  Status info() const { return status_; }
  double distance() const { return distance_; }
  /// Monotone path of (reference index, query index) pairs from (0, 0) to (R − 1, Q − 1).
  const std::vector<std::pair<int, int>>& path() const { return path_; }
  /// Warp: reference phase in [0, 1] of each query sample (mean of its matched reference indices / (R − 1)).
  const Eigen::VectorXd& warp() const { return warp_; }
  /// The query brought onto the reference's time axis: R x d, row r = mean of the query samples matched to r.
  const Eigen::MatrixXd& aligned() const { return aligned_; }

 private:
  Options options_;
  Status status_ = Status::NotComputed;
  double distance_ = 0.0;
  std::vector<std::pair<int, int>> path_;
  Eigen::VectorXd warp_;
  Eigen::MatrixXd aligned_;
};

}  // namespace aspace::analysis
