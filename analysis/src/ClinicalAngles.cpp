#include "aspace/analysis/ClinicalAngles.h"
#include "aspace/analysis/AngleUnits.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace aspace::analysis {
namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
constexpr double degrees = kDegreesPerRadian;

constexpr std::array<std::string_view, kClinicalChannelCount> channel_names = {
    "left_hip_flexion",    "left_hip_abduction",    "left_hip_rotation",
    "left_knee_flexion",   "left_knee_abduction",   "left_knee_rotation",
    "left_ankle_flexion",  "left_ankle_abduction",  "left_ankle_rotation",
    "right_hip_flexion",   "right_hip_abduction",   "right_hip_rotation",
    "right_knee_flexion",  "right_knee_abduction",  "right_knee_rotation",
    "right_ankle_flexion", "right_ankle_abduction", "right_ankle_rotation",
    "pelvis_tilt",         "pelvis_obliquity",      "pelvis_rotation",
    "left_foot_progression", "right_foot_progression"};

constexpr std::array<std::string_view, kClinicalJointCount> joint_names = {
    "left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle", "pelvis", "left_foot", "right_foot"};

// Relative rotation Pᵀ D: the distal axes expressed in the proximal frame.
Eigen::Matrix3d relative(const Eigen::Matrix3d& p, const Eigen::Matrix3d& d) { return p.transpose() * d; }

void fill(double* out, int first, int count) { std::fill(out + first, out + first + count, nan_value); }

}  // namespace

std::string_view clinicalChannelName(int channel) {
  return channel >= 0 && channel < kClinicalChannelCount ? channel_names[static_cast<std::size_t>(channel)] : "";
}

std::string_view clinicalJointName(int joint) {
  return joint >= 0 && joint < kClinicalJointCount ? joint_names[static_cast<std::size_t>(joint)] : "";
}

int clinicalJointOf(int channel) {
  if (channel < 0 || channel >= kClinicalChannelCount) return -1;
  if (channel < 21) return channel / 3;
  return channel == 21 ? static_cast<int>(ClinicalJoint::LeftFoot) : static_cast<int>(ClinicalJoint::RightFoot);
}

int clinicalJointFirstChannel(int joint) {
  if (joint < 0 || joint >= kClinicalJointCount) return -1;
  return joint < 7 ? 3 * joint : 21 + (joint - 7);
}

int clinicalJointChannelCount(int joint) { return joint < 0 || joint >= kClinicalJointCount ? 0 : (joint < 7 ? 3 : 1); }

int clinicalChannelFromName(std::string_view name) {
  for (int c = 0; c < kClinicalChannelCount; ++c)
    if (channel_names[static_cast<std::size_t>(c)] == name) return c;
  return -1;
}

Eigen::Vector3d cardanYXZ(const Eigen::Matrix3d& proximal, const Eigen::Matrix3d& distal) {
  // R = Ry(b) Rx(a) Rz(g): R(1,2) = -sin a, R(0,2)/R(2,2) = tan b, R(1,0)/R(1,1) = tan g.
  const Eigen::Matrix3d r = relative(proximal, distal);
  return {std::atan2(r(0, 2), r(2, 2)), std::asin(std::clamp(-r(1, 2), -1.0, 1.0)), std::atan2(r(1, 0), r(1, 1))};
}

Eigen::Vector3d cardanYZX(const Eigen::Matrix3d& proximal, const Eigen::Matrix3d& distal) {
  // R = Ry(b) Rz(a) Rx(g): R(1,0) = sin a, -R(2,0)/R(0,0) = tan b, -R(1,2)/R(1,1) = tan g.
  const Eigen::Matrix3d r = relative(proximal, distal);
  return {std::atan2(-r(2, 0), r(0, 0)), std::asin(std::clamp(r(1, 0), -1.0, 1.0)), std::atan2(-r(1, 2), r(1, 1))};
}

void clinicalAngles(const SegmentFrames& f, double* out) {
  using S = SegmentFrames::Segment;
  for (int side = 0; side < 2; ++side) {
    // Left and right segments share axes (Y to the left), so the right side's frontal and
    // transverse angles come out mirrored: s flips them so that adduction, varus and internal
    // rotation are positive on both sides.
    const double s = side == 0 ? 1.0 : -1.0;
    const int base = side == 0 ? 0 : 9;
    const S thigh = side == 0 ? S::LeftThigh : S::RightThigh;
    const S shank = side == 0 ? S::LeftShank : S::RightShank;
    const S knee_shank = side == 0 ? S::LeftKneeShank : S::RightKneeShank;
    const S foot = side == 0 ? S::LeftFoot : S::RightFoot;
    if (f.has(S::Pelvis) && f.has(thigh)) {
      const Eigen::Vector3d a = cardanYXZ(f.axes[S::Pelvis], f.axes[thigh]) * degrees;
      out[base + 0] = -a(0);  // the thigh's Z tilts backwards when the hip flexes
      out[base + 1] = -s * a(1);
      out[base + 2] = -s * a(2);
    } else {
      fill(out, base, 3);
    }
    if (f.has(thigh) && f.has(knee_shank)) {
      const Eigen::Vector3d a = cardanYXZ(f.axes[thigh], f.axes[knee_shank]) * degrees;
      out[base + 3] = a(0);
      out[base + 4] = -s * a(1);
      out[base + 5] = -s * a(2);
    } else {
      fill(out, base + 3, 3);
    }
    if (f.has(shank) && f.has(foot)) {
      // Y, then Z (the foot's vertical: toe-in / toe-out), then X (the foot's long axis).
      const Eigen::Vector3d a = cardanYZX(f.axes[shank], f.axes[foot]) * degrees;
      out[base + 6] = -a(0);       // dorsiflexion positive
      out[base + 7] = s * a(2);    // about the foot's long axis
      out[base + 8] = -s * a(1);   // internal rotation positive
    } else {
      fill(out, base + 6, 3);
    }
    if (f.has(foot)) {
      const Eigen::Vector3d a = cardanYXZ(f.progression, f.axes[foot]) * degrees;
      out[21 + side] = -s * a(2);
    } else {
      out[21 + side] = nan_value;
    }
  }
  if (f.has(S::Pelvis)) {
    const Eigen::Vector3d a = cardanYXZ(f.progression, f.axes[S::Pelvis]) * degrees;
    out[18] = a(0);   // anterior tilt positive
    out[19] = -a(1);  // right side up positive (Plug-in Gait's RPelvisAngles)
    out[20] = a(2);   // right side forward positive
  } else {
    fill(out, 18, 3);
  }
}

std::optional<Eigen::Matrix3d> frameFromZY(const Eigen::Vector3d& z, const Eigen::Vector3d& y_hint) {
  const double zn = z.norm();
  if (!(zn > 0) || !std::isfinite(zn)) return std::nullopt;
  const Eigen::Vector3d zu = z / zn;
  Eigen::Vector3d x = y_hint.cross(zu);
  const double xn = x.norm();
  if (!(xn > 1e-9 * std::max(1.0, y_hint.norm())) || !std::isfinite(xn)) return std::nullopt;
  x /= xn;
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = zu.cross(x);
  r.col(2) = zu;
  return r;
}

std::optional<Eigen::Matrix3d> frameFromXY(const Eigen::Vector3d& x, const Eigen::Vector3d& y_hint) {
  const double xn = x.norm();
  if (!(xn > 0) || !std::isfinite(xn)) return std::nullopt;
  const Eigen::Vector3d xu = x / xn;
  Eigen::Vector3d z = xu.cross(y_hint);
  const double zn = z.norm();
  if (!(zn > 1e-9 * std::max(1.0, y_hint.norm())) || !std::isfinite(zn)) return std::nullopt;
  z /= zn;
  Eigen::Matrix3d r;
  r.col(0) = xu;
  r.col(1) = z.cross(xu);
  r.col(2) = z;
  return r;
}

Eigen::Matrix3d rotateAboutOwnAxis(const Eigen::Matrix3d& frame, int axis, double radians) {
  Eigen::Vector3d k = Eigen::Vector3d::Zero();
  k(axis) = 1.0;
  return frame * Eigen::AngleAxisd(radians, k).toRotationMatrix();
}

std::optional<Eigen::Matrix3d> progressionFrame(const Eigen::MatrixX3d& origin, const Eigen::MatrixX3d& forward,
                                                const Eigen::Vector3d& up_in, bool snapToAxis, double minDisplacement) {
  if (!(up_in.norm() > 0)) return std::nullopt;
  const Eigen::Vector3d up = up_in.normalized();
  const auto horizontal = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - v.dot(up) * up; };
  int first = -1, last = -1;
  for (Eigen::Index f = 0; f < origin.rows(); ++f)
    if (origin.row(f).allFinite()) {
      if (first < 0) first = static_cast<int>(f);
      last = static_cast<int>(f);
    }
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  if (first >= 0) direction = horizontal((origin.row(last) - origin.row(first)).transpose());
  if (!(direction.norm() >= minDisplacement)) {
    direction.setZero();
    for (Eigen::Index f = 0; f < forward.rows(); ++f)
      if (forward.row(f).allFinite()) direction += horizontal(forward.row(f).transpose());
  }
  if (!(direction.norm() > 1e-9)) return std::nullopt;
  if (snapToAxis) {
    int upAxis = 0;
    up.cwiseAbs().maxCoeff(&upAxis);
    int best = -1;
    for (int a = 0; a < 3; ++a)
      if (a != upAxis && (best < 0 || std::abs(direction(a)) > std::abs(direction(best)))) best = a;
    const double sign = direction(best) < 0 ? -1.0 : 1.0;
    direction.setZero();
    direction(best) = sign;
    direction = horizontal(direction);
  }
  Eigen::Matrix3d r;
  r.col(0) = direction.normalized();
  r.col(2) = up;
  r.col(1) = up.cross(r.col(0));
  return r;
}

}  // namespace aspace::analysis
