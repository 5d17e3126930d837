#include "aspace/analysis/ActionModel.h"

namespace aspace::analysis {

const ActionModel* ActionModel::withVariant(const std::string& variant_tag) const {
  if (variant == variant_tag) return this;
  for (const ActionModel& v : variants)
    if (v.variant == variant_tag) return &v;
  return nullptr;
}

std::vector<int> ActionModel::Stability::detectedIndex() const {
  std::vector<int> out;
  if (dropped.empty()) return out;
  std::size_t d = 0;
  for (int i = 0; out.size() < keyFrames.size(); ++i) {
    if (d < dropped.size() && dropped[d].detectedIndex == i) {
      ++d;
      continue;
    }
    out.push_back(i);
  }
  return out;
}

ASpace ActionModel::aspace() const {
  return ASpace::fromParts(mean, eigenvectors, eigenvalues, m, varianceThreshold, postureCount);
}

Eigen::MatrixXd ActionModel::pActionControlPoints() const {
  Eigen::MatrixXd points(keyFrames.size(), m);
  for (size_t k = 0; k < keyFrames.size(); ++k) {
    if (keyFrames[k].coords.size() != m) return Eigen::MatrixXd();
    points.row(k) = keyFrames[k].coords.transpose();
  }
  return points;
}

Eigen::VectorXd ActionModel::pActionPhases() const {
  Eigen::VectorXd phases(keyFrames.size());
  for (size_t k = 0; k < keyFrames.size(); ++k) phases(k) = keyFrames[k].p;
  return phases;
}

PAction ActionModel::pAction() const {
  PAction f;
  f.compute(pActionControlPoints(), pActionPhases());
  return f;
}

Synchroniser::Reference ActionModel::synchronisationReference() const {
  Synchroniser::Reference ref;
  ref.keyFrames = pActionControlPoints();
  ref.arcs.resize(keyFrames.size());
  for (size_t k = 0; k < keyFrames.size(); ++k) ref.arcs(k) = keyFrames[k].arc;
  ref.weights = eigenvalues.head(m).cwiseInverse();
  ref.phases.resize(keyFrames.size());
  for (size_t k = 0; k < keyFrames.size(); ++k) ref.phases(k) = keyFrames[k].gaitCyclePercent / 100.0;
  return ref;
}

}  // namespace aspace::analysis
