#include "aspace/analysis/BodyModel.h"

#include <cmath>
#include <limits>

namespace aspace::analysis {

namespace {
using J = Joint;
constexpr std::array<BodyModel::Limb, BodyModel::kLimbCount> kLimbs = {{
    {"hip", J::LeftHip, J::RightHip, -1},
    {"torso", J::Pelvis, J::Thorax, 0},
    {"shoulder", J::LeftShoulder, J::RightShoulder, 1},
    {"neck", J::Thorax, J::Head, 1},
    {"left_thigh", J::LeftHip, J::LeftKnee, 0},
    {"right_thigh", J::RightHip, J::RightKnee, 0},
    {"left_leg", J::LeftKnee, J::LeftAnkle, 4},
    {"right_leg", J::RightKnee, J::RightAnkle, 5},
    {"left_arm", J::LeftShoulder, J::LeftElbow, 2},
    {"right_arm", J::RightShoulder, J::RightElbow, 2},
    {"left_forearm", J::LeftElbow, J::LeftWrist, 8},
    {"right_forearm", J::RightElbow, J::RightWrist, 9},
}};
constexpr std::array<int, 12> kFullLimbs = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
constexpr std::array<int, 5> kLowerLimbs = {0, 4, 5, 6, 7};
constexpr std::array<std::string_view, 3> kAngleNames = {"elevation", "latitude", "longitude"};
}  // namespace

const std::array<BodyModel::Limb, BodyModel::kLimbCount>& BodyModel::limbs() { return kLimbs; }

std::span<const int> BodyModel::limbsOf(PostureVariant v) {
  if (v == PostureVariant::LowerBody) return {kLowerLimbs.data(), kLowerLimbs.size()};
  return {kFullLimbs.data(), kFullLimbs.size()};
}

int BodyModel::postureSize(PostureVariant v) { return 1 + 3 * static_cast<int>(limbsOf(v).size()); }

std::string_view BodyModel::variantName(PostureVariant v) {
  return v == PostureVariant::LowerBody ? "lower" : "full";
}

std::string_view BodyModel::variantTag(PostureVariant v) {
  return v == PostureVariant::LowerBody ? "lower-body-16" : "full-body-37";
}

std::optional<PostureVariant> BodyModel::variantFromName(std::string_view name) {
  for (PostureVariant v : {PostureVariant::FullBody, PostureVariant::LowerBody})
    if (name == variantTag(v) || name == variantName(v)) return v;
  return std::nullopt;
}

std::string BodyModel::entryName(PostureVariant v, int i) {
  if (i == 0) return "u";
  if (i < 0 || i >= postureSize(v)) return {};
  const int limb = limbsOf(v)[static_cast<size_t>((i - 1) / 3)];
  return std::string(kLimbs[static_cast<size_t>(limb)].name) + "." +
         std::string(kAngleNames[static_cast<size_t>((i - 1) % 3)]);
}

std::uint32_t BodyModel::requiredJoints(PostureVariant v) {
  std::uint32_t mask = 1u << index(J::Pelvis);
  for (int limb : limbsOf(v)) {
    mask |= 1u << index(kLimbs[static_cast<size_t>(limb)].from);
    mask |= 1u << index(kLimbs[static_cast<size_t>(limb)].to);
  }
  return mask;
}

Eigen::Vector3d BodyModel::absoluteAngles(const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  const Eigen::Vector3d v = d - p;
  // atan(a / b) with b >= 0 is atan2(a, b); atan2(0, 0) = 0 instead of NaN.
  return {std::atan2(v.y(), std::hypot(v.x(), v.z())), std::atan2(v.x(), std::hypot(v.y(), v.z())),
          std::atan2(v.z(), std::hypot(v.x(), v.y()))};
}

bool BodyModel::posture(const JointFrame& joints, double u, PostureVariant v, double* out) {
  const int n = postureSize(v);
  const std::uint32_t need = requiredJoints(v);
  if ((joints.valid & need) != need || !std::isfinite(u)) {
    for (int i = 0; i < n; ++i) out[i] = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  std::array<Eigen::Vector3d, kLimbCount> absolute;
  for (int limb : limbsOf(v)) {
    const Limb& l = kLimbs[static_cast<size_t>(limb)];
    absolute[static_cast<size_t>(limb)] = absoluteAngles(joints.at(l.from), joints.at(l.to));
  }
  out[0] = u;
  int k = 1;
  for (int limb : limbsOf(v)) {
    const Limb& l = kLimbs[static_cast<size_t>(limb)];
    Eigen::Vector3d a = absolute[static_cast<size_t>(limb)];
    if (l.parent >= 0) a -= absolute[static_cast<size_t>(l.parent)];
    out[k++] = a.x();
    out[k++] = a.y();
    out[k++] = a.z();
  }
  return true;
}

}  // namespace aspace::analysis
