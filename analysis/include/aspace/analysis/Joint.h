#pragma once
// aspace::analysis — the 15 joints of the body model (docs/method.md §2) plus two optional foot
// landmarks (heels) used only by foot-strike detection, and a frame of their positions.
#include <Eigen/Core>
#include <cstdint>
#include <string_view>

namespace aspace::analysis {

/// Joint indices, in docs/method.md §2 order. LeftHeel/RightHeel are landmarks, not joints of the model.
enum class Joint : int {
  Pelvis = 0,
  LeftHip,
  RightHip,
  LeftKnee,
  RightKnee,
  LeftAnkle,
  RightAnkle,
  Thorax,
  LeftShoulder,
  RightShoulder,
  LeftElbow,
  RightElbow,
  LeftWrist,
  RightWrist,
  Head,
  LeftHeel,
  RightHeel,
};

inline constexpr int kJointCount = 15;       ///< joints of the body model
inline constexpr int kLandmarkCount = 17;    ///< joints + heel landmarks

constexpr int index(Joint j) { return static_cast<int>(j); }

/// snake_case name ("left_knee"); "" for an index out of range.
std::string_view jointName(int joint);
/// Joint index for a snake_case name, or -1.
int jointFromName(std::string_view name);

/// Positions of the joints and landmarks in one frame; column j is landmark j.
/// `valid` bit j is set when column j holds a position (otherwise the column is NaN).
struct JointFrame {
  Eigen::Matrix<double, 3, kLandmarkCount> position;
  std::uint32_t valid = 0;

  bool isValid(Joint j) const { return (valid >> index(j)) & 1u; }
  bool isValid(int j) const { return (valid >> j) & 1u; }
  Eigen::Vector3d at(Joint j) const { return position.col(index(j)); }
};

}  // namespace aspace::analysis
