#pragma once
// aspace::analysis — clinical joint angles in the conventions of the conventional gait model
// (Plug-in Gait; docs/kinematics.md): from the orientations of pelvis, thighs, shanks and feet to
// hip, knee and ankle flexion / abduction / rotation, pelvis tilt / obliquity / rotation and foot
// progression, with Plug-in Gait's Cardan sequences and signs. Frame builders (PlugInGait for
// markers, SkeletonSegments for ASF/AMC and BVH) produce the segment frames; this file only turns
// them into angles.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace aspace::analysis {

/// The angle channels, in output order (also the CSV column order of `aspace kinematics`).
enum class ClinicalChannel : int {
  LeftHipFlexion, LeftHipAbduction, LeftHipRotation,
  LeftKneeFlexion, LeftKneeAbduction, LeftKneeRotation,
  LeftAnkleFlexion, LeftAnkleAbduction, LeftAnkleRotation,
  RightHipFlexion, RightHipAbduction, RightHipRotation,
  RightKneeFlexion, RightKneeAbduction, RightKneeRotation,
  RightAnkleFlexion, RightAnkleAbduction, RightAnkleRotation,
  PelvisTilt, PelvisObliquity, PelvisRotation,
  LeftFootProgression, RightFootProgression,
};
inline constexpr int kClinicalChannelCount = 23;

/// Groups of channels that stand or fall together (one joint of one side, the pelvis, a foot).
enum class ClinicalJoint : int { LeftHip, LeftKnee, LeftAnkle, RightHip, RightKnee, RightAnkle, Pelvis, LeftFoot, RightFoot };
inline constexpr int kClinicalJointCount = 9;

/// "left_hip_flexion", ..., "pelvis_tilt", "left_foot_progression".
std::string_view clinicalChannelName(int channel);
/// "left_hip", ..., "pelvis", "left_foot".
std::string_view clinicalJointName(int joint);
/// The joint a channel belongs to.
int clinicalJointOf(int channel);
/// First channel of a joint and how many it has (3, or 1 for a foot's progression).
int clinicalJointFirstChannel(int joint);
int clinicalJointChannelCount(int joint);
/// Index of a channel name, or -1.
int clinicalChannelFromName(std::string_view name);

/// Orientations of the segments in one frame. Every frame has its axes as columns of a rotation
/// matrix in the laboratory frame: X anterior, Y to the subject's LEFT (for both sides), Z up /
/// proximal. The foot is given the same way (X along the foot towards the toes, Z up), i.e. Plug-in
/// Gait's foot axes relabelled; the shank is the one the ankle uses (with tibial torsion), and
/// `kneeShank` the one the knee uses (without it; equal when there is no torsion).
struct SegmentFrames {
  enum Segment : int { Pelvis, LeftThigh, RightThigh, LeftShank, RightShank, LeftKneeShank, RightKneeShank,
                       LeftFoot, RightFoot, kCount };
  std::array<Eigen::Matrix3d, kCount> axes;
  std::uint32_t valid = 0;  ///< bit s set when axes[s] holds a frame
  /// The walking direction frame: X = direction of progression (horizontal), Z = up, Y = Z x X.
  Eigen::Matrix3d progression = Eigen::Matrix3d::Identity();

  bool has(Segment s) const { return (valid >> s) & 1u; }
  void set(Segment s, const Eigen::Matrix3d& r) {
    axes[s] = r;
    valid |= 1u << s;
  }
};

/// Cardan angles (radians) of `distal` relative to `proximal`: R = Pᵀ D = R_y(a0) R_x(a1) R_z(a2)
/// (flexion about the proximal Y, then about the floating X, then about the distal Z).
Eigen::Vector3d cardanYXZ(const Eigen::Matrix3d& proximal, const Eigen::Matrix3d& distal);
/// R = R_y(a0) R_z(a1) R_x(a2) (the ankle's sequence on the relabelled foot).
Eigen::Vector3d cardanYZX(const Eigen::Matrix3d& proximal, const Eigen::Matrix3d& distal);

/// The 23 channels of one frame in degrees with Plug-in Gait's signs (docs/kinematics.md):
/// flexion, hip/knee adduction (varus) and internal rotation positive; ankle dorsiflexion positive;
/// pelvis angles as Plug-in Gait's right-side pelvis (anterior tilt, right side up, right side
/// forward positive); foot progression internal (toe-in) positive. NaN where a segment is missing.
void clinicalAngles(const SegmentFrames& frames, double* out);

/// Orthonormal frame from a primary axis and a hint for a second: returns columns X, Y, Z with
/// Z along `z` and Y as close to `y_hint` as orthogonality allows. nullopt when degenerate.
std::optional<Eigen::Matrix3d> frameFromZY(const Eigen::Vector3d& z, const Eigen::Vector3d& y_hint);
/// Columns X, Y, Z with X along `x` and Y as close to `y_hint` as orthogonality allows.
std::optional<Eigen::Matrix3d> frameFromXY(const Eigen::Vector3d& x, const Eigen::Vector3d& y_hint);

/// Rotation of `frame` about its own axis (0 = X, 1 = Y, 2 = Z) by `radians` (right hand).
Eigen::Matrix3d rotateAboutOwnAxis(const Eigen::Matrix3d& frame, int axis, double radians);

/// The direction-of-progression frame of a trial, from its pelvis origin trajectory (frames x 3,
/// NaN rows where unseen) and the laboratory up vector: the horizontal displacement between the
/// first and last frames where the pelvis is seen; `snapToAxis` rounds it to the nearest horizontal
/// laboratory axis (Plug-in Gait: walkways run along an axis). When the pelvis moves less than
/// `minDisplacement` metres (treadmill, standing), the mean horizontal pelvis X axis is used
/// instead (`pelvisForward`, frames x 3, may be empty). nullopt when neither is available.
std::optional<Eigen::Matrix3d> progressionFrame(const Eigen::MatrixX3d& pelvisOrigin, const Eigen::MatrixX3d& pelvisForward,
                                                const Eigen::Vector3d& up, bool snapToAxis, double minDisplacement = 0.25);

}  // namespace aspace::analysis
