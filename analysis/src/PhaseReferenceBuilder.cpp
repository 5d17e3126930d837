#include "aspace/analysis/PhaseReferenceBuilder.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace aspace::analysis {

PhaseTrackerConfig TrackerCalibration::trackerConfig(double frame_rate_hz) const {
  PhaseTrackerConfig c;
  c.frame_rate_hz = frame_rate_hz;
  c.likelihood_scale = likelihood_scale;
  c.min_stride_hz = min_stride_hz;
  c.max_stride_hz = max_stride_hz;
  c.frequency_bins = frequency_bins;
  return c;
}

PhaseReference PhaseReferenceBuilder::build(const ActionModel& model, int bins, double phase_offset) {
  const int S = static_cast<int>(model.meanManifold.rows());
  const int m = model.m;
  if (S < 2 || model.meanManifold.cols() != m || m < 1)
    throw std::invalid_argument("action model: mean manifold has " + std::to_string(S) + " x " +
                                std::to_string(model.meanManifold.cols()) + " values, expected at least 2 x m (m = " +
                                std::to_string(m) + ")");
  if (model.eigenvalues.size() < m)
    throw std::invalid_argument("action model: " + std::to_string(model.eigenvalues.size()) +
                                " eigenvalues, expected at least m = " + std::to_string(m));
  if (model.keyFrames.empty()) throw std::invalid_argument("action model: no key-frames");
  if (bins < 8) throw std::invalid_argument("phase reference: " + std::to_string(bins) + " bins, expected >= 8");
  PhaseReference ref;
  ref.samples.resize(bins, m);
  if (!std::isfinite(phase_offset)) throw std::invalid_argument("phase reference: phase offset is not finite");
  const double offset = phase_offset - std::floor(phase_offset);
  for (int i = 0; i < bins; ++i) {
    // Bin i is the tracked phase i / bins, the model's phase i / bins − offset; row r of the
    // manifold sits at p = r / S (cyclic: row S would be row 0).
    double p = static_cast<double>(i) / bins - offset;
    p -= std::floor(p);
    const double pos = p * S;
    const int r0 = static_cast<int>(std::floor(pos)) % S;
    const int r1 = (r0 + 1) % S;
    const double a = pos - std::floor(pos);
    ref.samples.row(i) = (1 - a) * model.meanManifold.row(r0) + a * model.meanManifold.row(r1);
  }
  ref.weights = model.eigenvalues.head(m).cwiseMax(1e-12).cwiseInverse();
  auto tracked = [&](int k) {
    const double p = model.keyFrames[k].p + offset;
    return p - std::floor(p);
  };
  std::vector<int> order(model.keyFrames.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return tracked(a) < tracked(b); });
  for (int k : order) {
    ref.keyframe_phase.push_back(tracked(k));
    ref.keyframe_arc.push_back(model.keyFrames[k].arc - std::floor(model.keyFrames[k].arc));
  }
  // Arc lengths follow the key-frames' own order along f; sorting by p keeps them cyclically
  // increasing, which the tracker's validate() checks.
  return ref;
}

Eigen::MatrixXd PhaseReferenceBuilder::referencePostures(const ActionModel& model, const PhaseReference& reference) {
  const int m = model.m;
  const Eigen::MatrixXd Em = model.eigenvectors.leftCols(m);
  Eigen::MatrixXd X = reference.samples * Em.transpose();
  X.rowwise() += model.mean.transpose();
  return X;
}

}  // namespace aspace::analysis
