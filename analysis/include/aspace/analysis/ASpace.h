#pragma once
// aspace::analysis — the aSpace Ω = (E, Λ, x̄): principal components of pooled training postures
// (González et al. 2005, Eqs. 6-11; docs/method.md §5). compute() accumulates the n x n covariance in
// blocks, so time is linear in the number of postures and memory is O(n²), never O(N²).
#include <Eigen/Core>
#include <vector>

namespace aspace::analysis {

class ASpace {
 public:
  enum class Status { Ok, NotComputed, TooFewPostures, NonFinite, InvalidThreshold, ShapeMismatch };
  using ValidFlags = Eigen::Array<bool, Eigen::Dynamic, 1>;

  ASpace() = default;

  /// postures: N x n (rows = postures). valid (size N, or empty = all) selects the rows used.
  /// threshold: keep the smallest m with cumulative explained variance >= threshold.
  ASpace& compute(const Eigen::MatrixXd& postures, const ValidFlags& valid = ValidFlags(),
                  double threshold = 0.95);
  /// Pools several posture blocks (e.g. one per stride) without concatenating them.
  ASpace& compute(const std::vector<const Eigen::MatrixXd*>& blocks,
                  const std::vector<const ValidFlags*>& valid, double threshold = 0.95);
  /// Rebuilds an aSpace from stored parts (model file). E: n x n columns descending by eigenvalue.
  static ASpace fromParts(const Eigen::VectorXd& mean, const Eigen::MatrixXd& eigenvectors,
                          const Eigen::VectorXd& eigenvalues, int m, double threshold,
                          long long postureCount);

  Status info() const { return status_; }
  int dimension() const { return static_cast<int>(mean_.size()); }
  int m() const { return m_; }
  double threshold() const { return threshold_; }
  long long postureCount() const { return count_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  /// All n eigenvectors as columns, by descending eigenvalue.
  const Eigen::MatrixXd& eigenvectors() const { return eigenvectors_; }
  /// Full spectrum Λ, descending.
  const Eigen::VectorXd& eigenvalues() const { return eigenvalues_; }
  /// Fraction of total variance explained by the first m components.
  double explainedVariance() const;

  /// y = E_mᵀ (x − x̄), m values.
  Eigen::VectorXd project(const Eigen::VectorXd& x) const;
  /// Rows of X (N x n) projected: N x m.
  Eigen::MatrixXd projectRows(const Eigen::MatrixXd& X) const;
  /// x̂ = x̄ + E_m y.
  Eigen::VectorXd backProject(const Eigen::VectorXd& y) const;
  Eigen::MatrixXd backProjectRows(const Eigen::MatrixXd& Y) const;
  /// Corrected Mahalanobis distance in aSpace coordinates: d(y) = Σ_k y_k² / λ_k (docs/method.md §6).
  double whitenedDistance(const Eigen::VectorXd& y) const;
  /// 1/λ_k for k < m (weights of the whitened distance).
  Eigen::VectorXd inverseEigenvalues() const;

 private:
  void finish(const Eigen::MatrixXd& scatter, long long count, double threshold);

  Status status_ = Status::NotComputed;
  Eigen::VectorXd mean_;
  Eigen::MatrixXd eigenvectors_;
  Eigen::VectorXd eigenvalues_;
  int m_ = 0;
  double threshold_ = 0.95;
  long long count_ = 0;
};

}  // namespace aspace::analysis
