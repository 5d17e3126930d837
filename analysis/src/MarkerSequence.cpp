#include "aspace/analysis/MarkerSequence.h"

#include <limits>

namespace aspace::analysis {

void MarkerSequence::resize(int frames, int markers) {
  positions.setConstant(frames, 3 * markers, std::numeric_limits<double>::quiet_NaN());
  missing.setConstant(frames, markers, 1);
  residual.setConstant(frames, markers, -1.0f);
}

void MarkerSequence::setPosition(int frame, int marker, const Eigen::Vector3d& p) {
  positions.block<1, 3>(frame, 3 * marker) = p.transpose();
  missing(frame, marker) = 0;
  if (residual.size() > 0 && residual(frame, marker) < 0) residual(frame, marker) = 0.0f;
}

void MarkerSequence::setMissing(int frame, int marker) {
  positions.block<1, 3>(frame, 3 * marker).setConstant(std::numeric_limits<double>::quiet_NaN());
  missing(frame, marker) = 1;
  if (residual.size() > 0) residual(frame, marker) = -1.0f;
}

int MarkerSequence::indexOf(std::string_view label) const {
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == label) return static_cast<int>(i);
  return -1;
}

}  // namespace aspace::analysis
