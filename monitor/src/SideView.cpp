#include "aspace/monitor/SideView.h"

#include <Eigen/Geometry>

namespace aspace::monitor {

using analysis::Joint;

bool SideView::fit(const analysis::JointFrame& joints, const analysis::UpAxis& up) {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  u[up.axis] = up.sign;
  for (auto [left, right] : {std::pair{Joint::LeftHip, Joint::RightHip}, std::pair{Joint::LeftShoulder, Joint::RightShoulder}}) {
    if (!joints.isValid(left) || !joints.isValid(right)) continue;
    const Eigen::Vector3d across = joints.at(right) - joints.at(left);
    // Right-handed: up x (left -> right) points where the walker faces.
    Eigen::Vector3d f = u.cross(across);
    if (f.norm() < 1e-6) continue;
    forward_ = f.normalized();
    up_ = u;
    origin_ = joints.isValid(Joint::Pelvis) ? joints.at(Joint::Pelvis) : Eigen::Vector3d(0.5 * (joints.at(left) + joints.at(right)));
    return true;
  }
  return false;
}

}  // namespace aspace::monitor
