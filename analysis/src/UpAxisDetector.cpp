#include "aspace/analysis/UpAxisDetector.h"

#include <cmath>

namespace aspace::analysis {

Eigen::Matrix3d UpAxis::toInternal() const {
  Eigen::Matrix3d r;
  switch (axis) {
    case 0:  // x up: y' = s x, x' = -s y, z' = z
      r << 0, -sign, 0, sign, 0, 0, 0, 0, 1;
      break;
    case 2:  // z up: y' = s z, z' = -s y, x' = x
      r << 1, 0, 0, 0, 0, sign, 0, -sign, 0;
      break;
    default:  // y up: identity, or a half turn about x for -y
      r << 1, 0, 0, 0, sign, 0, 0, 0, sign;
      break;
  }
  return r;
}

std::optional<UpAxis> UpAxis::declared(char letter) {
  switch (letter) {
    case 'x': case 'X': return UpAxis{0, 1};
    case 'y': case 'Y': return UpAxis{1, 1};
    case 'z': case 'Z': return UpAxis{2, 1};
    default: return std::nullopt;
  }
}

namespace {
constexpr Joint kTops[] = {Joint::Head, Joint::Thorax, Joint::LeftShoulder, Joint::RightShoulder, Joint::Pelvis};
constexpr Joint kFeet[] = {Joint::LeftAnkle, Joint::RightAnkle, Joint::LeftHeel, Joint::RightHeel};

std::optional<Eigen::Vector3d> topAboveFeet(const JointFrame& joints, Joint top) {
  if (!joints.isValid(top)) return std::nullopt;
  Eigen::Vector3d feet = Eigen::Vector3d::Zero();
  int count = 0;
  for (Joint b : kFeet)
    if (joints.isValid(b)) {
      feet += joints.at(b);
      ++count;
    }
  if (count == 0) return std::nullopt;
  return Eigen::Vector3d(joints.at(top) - feet / count);
}
}  // namespace

std::optional<Eigen::Vector3d> UpAxisRule::headAboveFeet(const JointFrame& joints) {
  for (Joint top : kTops)
    if (joints.isValid(top)) return topAboveFeet(joints, top);
  return std::nullopt;
}

std::optional<UpAxis> UpAxisRule::fromVector(const Eigen::Vector3d& v) {
  Eigen::Index axis = 0;
  v.cwiseAbs().maxCoeff(&axis);
  if (!(std::fabs(v[axis]) > kMinHeightM)) return std::nullopt;
  return UpAxis{static_cast<int>(axis), v[axis] > 0 ? 1 : -1};
}

UpAxisDetector& UpAxisDetector::compute(const MarkerSequence& markers, const MarkerSetBinding& binding) {
  status_ = Status::NoData;
  frames_used_ = 0;
  confidence_ = 0.0;
  JointFrame jf;
  for (Joint top : kTops) {
    if (!binding.resolves(top)) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int f = 0; f < markers.frameCount(); ++f) {
      binding.computeJoints(markers.positions.row(f).data(), jf);
      if (const auto v = topAboveFeet(jf, top)) {
        sum += *v;
        ++n;
      }
    }
    if (n == 0) continue;
    const Eigen::Vector3d mean = sum / n;
    const auto up = UpAxisRule::fromVector(mean);
    if (!up) continue;
    up_ = *up;
    confidence_ = std::abs(mean(up_.axis)) / mean.norm();
    frames_used_ = n;
    status_ = Status::Success;
    return *this;
  }
  return *this;
}

}  // namespace aspace::analysis
