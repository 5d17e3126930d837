#pragma once
// aspace::analysis — clinical angles of skeleton recordings (ASF/AMC, BVH), where the motion is given
// as joint rotations rather than markers. Segment long axes come from the joint positions (hip to
// knee, knee to ankle, ankle to toe); their turn about that axis comes from the segment's rotation
// (the rest pose's left-right axis carried along); the pelvis is the root's rotation of the rest
// pose's frame. The rest pose stands in for Plug-in Gait's static trial for the foot (its
// plantarflexion and rotation become the static offsets). Angles then follow ClinicalAngles.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "aspace/analysis/ClinicalAngles.h"
#include "aspace/analysis/MarkerSequence.h"

namespace aspace::analysis {

/// Names of the points a skeleton dialect gives the joints (positions) and the segments (rotations).
struct SkeletonLayout {
  std::string name;
  std::string pelvis;               ///< point carrying the pelvis (root) rotation
  std::array<std::string, 2> hip;   ///< hip joint centre positions, left and right
  std::array<std::string, 2> knee;
  std::array<std::string, 2> ankle;
  std::array<std::string, 2> toe;
  std::array<std::string, 2> thigh;  ///< points carrying the thigh, shank and foot rotations
  std::array<std::string, 2> shank;
  std::array<std::string, 2> foot;
};

class SkeletonKinematics {
 public:
  enum class Status { Ok, NotComputed, UnknownSkeleton, NoRotations };
  using Rotations = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using RestPositions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

  /// CMU ASF/AMC bone names and the CMU BVH joint names (two conversions).
  static const std::vector<SkeletonLayout>& layouts();

  /// `markers`: joint positions as the readers give them (metres); `rotations`: frames x
  /// (4 * markers) unit quaternions (w, x, y, z) from the rest pose; `rest`: markers x 3 rest-pose
  /// positions. The layout is the first of layouts() whose pelvis, hips and knees all exist.
  SkeletonKinematics& compute(const MarkerSequence& markers, const Rotations& rotations, const RestPositions& rest);

  Status info() const { return status_; }
  const std::string& layoutName() const { return layout_; }
  /// frames x kClinicalChannelCount, degrees, NaN where not available.
  const Eigen::MatrixXd& angles() const { return angles_; }
  const std::array<std::string, kClinicalJointCount>& unavailable() const { return unavailable_; }
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  Status status_ = Status::NotComputed;
  std::string layout_;
  Eigen::MatrixXd angles_;
  std::array<std::string, kClinicalJointCount> unavailable_;
  std::vector<std::string> notes_;
};

}  // namespace aspace::analysis
