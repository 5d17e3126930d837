#pragma once
// aspace::analysis — the mean manifold g(p): pointwise mean of the stride manifolds g_j at the
// same normalised time p, sampled on a cyclic grid p_i = i / S (paper Eq. 12, docs/method.md §6).
// Decision: no iterative refinement by re-alignment. Refinement aligns strides to a mean that
// they themselves define, which drifts and sharpens noise; key-frame synchronisation (Synchroniser)
// is the alignment step of this method, so the mean manifold stays the plain, order-independent
// average of linearly time-normalised strides.
#include <Eigen/Core>
#include <vector>

#include "aspace/analysis/StrideManifold.h"

namespace aspace::analysis {

class MeanManifold {
 public:
  enum class Status { Ok, NotComputed, NoStrides, InvalidStride, DimensionMismatch };

  MeanManifold& compute(const std::vector<StrideManifold>& strides, int samples = 200);

  Status info() const { return status_; }
  /// S x m samples; row i is g(i / S).
  const Eigen::MatrixXd& samples() const { return samples_; }
  int sampleCount() const { return static_cast<int>(samples_.rows()); }
  double phase(int i) const { return static_cast<double>(i) / static_cast<double>(samples_.rows()); }
  /// Whitened (corrected Mahalanobis) distance of every sample: d_i = Σ_k g_ik² / λ_k.
  Eigen::VectorXd mahalanobisProfile(const Eigen::VectorXd& eigenvalues) const;

 private:
  Status status_ = Status::NotComputed;
  Eigen::MatrixXd samples_;
};

}  // namespace aspace::analysis
