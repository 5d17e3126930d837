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

UpAxisDetector& UpAxisDetector::compute(const MarkerSequence& markers, const MarkerSetBinding& binding) {
  status_ = Status::NoData;
  frames_used_ = 0;
  confidence_ = 0.0;
  const Joint tops[] = {Joint::Head, Joint::Thorax, Joint::LeftShoulder, Joint::RightShoulder, Joint::Pelvis};
  const Joint bottoms[] = {Joint::LeftAnkle, Joint::RightAnkle, Joint::LeftHeel, Joint::RightHeel};
  JointFrame jf;
  for (Joint top : tops) {
    if (!binding.resolves(top)) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int f = 0; f < markers.frameCount(); ++f) {
      binding.computeJoints(markers.positions.row(f).data(), jf);
      if (!jf.isValid(top)) continue;
      Eigen::Vector3d feet = Eigen::Vector3d::Zero();
      int nf = 0;
      for (Joint b : bottoms)
        if (jf.isValid(b)) {
          feet += jf.at(b);
          ++nf;
        }
      if (nf == 0) continue;
      sum += jf.at(top) - feet / nf;
      ++n;
    }
    if (n == 0 || sum.norm() == 0.0) continue;
    Eigen::Index axis = 0;
    sum.cwiseAbs().maxCoeff(&axis);
    up_.axis = static_cast<int>(axis);
    up_.sign = sum(axis) >= 0 ? 1 : -1;
    confidence_ = std::abs(sum(axis)) / sum.norm();
    frames_used_ = n;
    status_ = Status::Success;
    return *this;
  }
  return *this;
}

}  // namespace aspace::analysis
