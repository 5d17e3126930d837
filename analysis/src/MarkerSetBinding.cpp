#include "aspace/analysis/MarkerSetBinding.h"

#include <cmath>
#include <limits>

namespace aspace::analysis {

MarkerSetBinding::MarkerSetBinding(std::string set_name,
                                   std::array<std::vector<Alternative>, kLandmarkCount> joints,
                                   int marker_count)
    : set_name_(std::move(set_name)), joints_(std::move(joints)), marker_count_(marker_count) {}

int MarkerSetBinding::resolvedJointCount() const {
  int n = 0;
  for (int j = 0; j < kJointCount; ++j) n += resolves(j) ? 1 : 0;
  return n;
}

std::vector<Joint> MarkerSetBinding::missingJoints() const {
  std::vector<Joint> out;
  for (int j = 0; j < kJointCount; ++j)
    if (!resolves(j)) out.push_back(static_cast<Joint>(j));
  return out;
}

bool MarkerSetBinding::coversFullBody() const { return resolvedJointCount() == kJointCount; }

bool MarkerSetBinding::coversLowerBody() const {
  for (Joint j : {Joint::Pelvis, Joint::LeftHip, Joint::RightHip, Joint::LeftKnee, Joint::RightKnee,
                  Joint::LeftAnkle, Joint::RightAnkle})
    if (!resolves(j)) return false;
  return true;
}

void MarkerSetBinding::computeJoints(const double* frame_xyz, JointFrame& out) const {
  out.valid = 0;
  out.position.setConstant(std::numeric_limits<double>::quiet_NaN());
  for (int j = 0; j < kLandmarkCount; ++j) {
    for (const Alternative& alt : joints_[static_cast<size_t>(j)]) {
      double x = 0.0, y = 0.0, z = 0.0;
      bool complete = true;
      for (const Term& t : alt) {
        const double* p = frame_xyz + 3 * t.marker;
        if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) {
          complete = false;
          break;
        }
        x += t.weight * p[0];
        y += t.weight * p[1];
        z += t.weight * p[2];
      }
      if (!complete) continue;
      out.position.col(j) << x, y, z;
      out.valid |= 1u << j;
      break;
    }
  }
}

}  // namespace aspace::analysis
