#pragma once
// ForwardKinematics — joint positions of an ASF skeleton for one AMC pose. Convention (Acclaim
// ASF v1.10): a bone's global rotation is R = R_parent * C * M * C^-1, with C the bone axis and
// M the product of its dof rotations, the first listed dof applied first (M = R_last ... R_first);
// its distal end is start + R * direction * length; the root's rotation is C_root * M * C_root^-1
// and its position the root offset plus its translation dofs. Storage is allocated once per
// skeleton; compute() does not allocate.
#include <Eigen/Core>
#include <vector>

#include "aspace/acquisition/AsfSkeleton.h"

namespace aspace::acquisition {

/// Rotation about axis 0 (x), 1 (y) or 2 (z) by `radians`.
Eigen::Matrix3d elementaryRotation(int axis, double radians);

class ForwardKinematics {
 public:
  explicit ForwardKinematics(const AsfSkeleton& skeleton);

  /// Values per bone in the skeleton's dof order, root first; angles in radians, translations
  /// in skeleton units. poseSize() values: root().order.size(), then each bone's dofs.
  int poseSize() const { return pose_size_; }
  /// Offset of bone `b`'s first value in a pose vector.
  int poseOffset(int bone) const { return offsets_[bone]; }
  int rootPoseOffset() const { return 0; }

  /// `pose` must hold poseSize() values.
  void compute(const double* pose);

  const Eigen::Vector3d& rootPosition() const { return root_position_; }
  const Eigen::Matrix3d& rootRotation() const { return root_rotation_; }
  const Eigen::Vector3d& boneStart(int b) const { return starts_[b]; }
  const Eigen::Vector3d& boneEnd(int b) const { return ends_[b]; }
  const Eigen::Matrix3d& boneRotation(int b) const { return rotations_[b]; }

 private:
  AsfSkeleton skeleton_;  // a copy (a few kB): no dangling reference to a caller's temporary
  std::vector<int> offsets_;
  int pose_size_ = 0;
  std::vector<Eigen::Matrix3d> axis_inverse_;
  Eigen::Matrix3d root_axis_inverse_;
  Eigen::Vector3d root_position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d root_rotation_ = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> starts_, ends_;
  std::vector<Eigen::Matrix3d> rotations_;
};

}  // namespace aspace::acquisition
