#pragma once
// SideView: the stick figure's camera. Projects lab-frame points onto the walker's sagittal plane:
// horizontal = walking direction (perpendicular to the hip line, or the shoulder line when the hips
// are missing, in the horizontal plane), vertical = the up axis, origin at the pelvis (or the mid
// point of the line used). A person on screen faces right.
#include <Eigen/Core>

#include "aspace/analysis/Joint.h"
#include "aspace/analysis/UpAxisDetector.h"

namespace aspace::monitor {

class SideView {
 public:
  /// Fits the view to one frame's joints. Returns false (and keeps no view) when neither the hips
  /// nor the shoulders are valid or their line is vertical.
  bool fit(const analysis::JointFrame& joints, const analysis::UpAxis& up);
  /// (forward, up) metres of `p` relative to the origin. Only after a successful fit().
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin_;
    return {d.dot(forward_), d.dot(up_)};
  }

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitY();
};

}  // namespace aspace::monitor
