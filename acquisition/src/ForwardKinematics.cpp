#include "aspace/acquisition/ForwardKinematics.h"

#include <cmath>

namespace aspace::acquisition {

Eigen::Matrix3d elementaryRotation(int axis, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  Eigen::Matrix3d r;
  switch (axis) {
    case 0: r << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: r << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: r << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return r;
}

namespace {
using Dof = AsfSkeleton::Dof;

/// Applies one dof value: rotations compose so that earlier dofs act first.
void applyDof(Dof dof, double value, Eigen::Matrix3d& rotation, Eigen::Vector3d& translation, double& length) {
  switch (dof) {
    case Dof::RX: rotation = elementaryRotation(0, value) * rotation; break;
    case Dof::RY: rotation = elementaryRotation(1, value) * rotation; break;
    case Dof::RZ: rotation = elementaryRotation(2, value) * rotation; break;
    case Dof::TX: translation.x() += value; break;
    case Dof::TY: translation.y() += value; break;
    case Dof::TZ: translation.z() += value; break;
    case Dof::L: length += value; break;
  }
}
}  // namespace

ForwardKinematics::ForwardKinematics(const AsfSkeleton& skeleton) : skeleton_(skeleton) {
  const auto& bones = skeleton.bones();
  pose_size_ = static_cast<int>(skeleton.root().order.size());
  offsets_.reserve(bones.size());
  for (const auto& bone : bones) {
    offsets_.push_back(pose_size_);
    pose_size_ += static_cast<int>(bone.dofs.size());
    axis_inverse_.push_back(bone.axis.transpose());
  }
  root_axis_inverse_ = skeleton.root().axis.transpose();
  starts_.assign(bones.size(), Eigen::Vector3d::Zero());
  ends_.assign(bones.size(), Eigen::Vector3d::Zero());
  rotations_.assign(bones.size(), Eigen::Matrix3d::Identity());
}

void ForwardKinematics::compute(const double* pose) {
  const auto& root = skeleton_.root();
  Eigen::Matrix3d motion = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double unusedLength = 0.0;
  for (std::size_t k = 0; k < root.order.size(); ++k) applyDof(root.order[k], pose[k], motion, translation, unusedLength);
  root_rotation_ = root.axis * motion * root_axis_inverse_;
  root_position_ = root.position + translation;

  const auto& bones = skeleton_.bones();
  for (std::size_t b = 0; b < bones.size(); ++b) {
    const auto& bone = bones[b];
    motion.setIdentity();
    translation.setZero();
    double length = bone.length;
    const double* values = pose + offsets_[b];
    for (std::size_t k = 0; k < bone.dofs.size(); ++k) applyDof(bone.dofs[k], values[k], motion, translation, length);
    const bool onRoot = bone.parent < 0;
    const Eigen::Matrix3d& parentRotation = onRoot ? root_rotation_ : rotations_[bone.parent];
    const Eigen::Vector3d& parentEnd = onRoot ? root_position_ : ends_[bone.parent];
    rotations_[b] = parentRotation * bone.axis * motion * axis_inverse_[b];
    // Translation dofs move the bone along its own axes.
    starts_[b] = parentEnd + parentRotation * bone.axis * translation;
    ends_[b] = starts_[b] + rotations_[b] * bone.direction * length;
  }
}

}  // namespace aspace::acquisition
