#include "aspace/analysis/HeadingNormaliser.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aspace::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double HeadingNormaliser::hipsYaw(const JointFrame& j) {
  if (!j.isValid(Joint::LeftHip) || !j.isValid(Joint::RightHip)) return kNaN;
  const Eigen::Vector3d right = j.at(Joint::RightHip) - j.at(Joint::LeftHip);
  // up x right with up = +Y: (right.z, 0, -right.x).
  const double fx = right.z(), fz = -right.x();
  if (std::hypot(fx, fz) < 1e-9) return kNaN;
  return std::atan2(fx, fz);
}

std::vector<double> HeadingNormaliser::headings(const std::vector<JointFrame>& joints, double rate_hz) const {
  const int n = static_cast<int>(joints.size());
  std::vector<double> yaw(static_cast<size_t>(n), kNaN);
  const int half = std::max(1, static_cast<int>(std::lround(options_.window_s * rate_hz)));
  const int p = index(Joint::Pelvis);
  for (int f = 0; f < n; ++f) {
    // Earliest and latest valid pelvis samples within the window, clipped to the recording.
    int a = -1, b = -1;
    for (int g = std::max(0, f - half); g <= std::min(n - 1, f + half); ++g)
      if (joints[static_cast<size_t>(g)].isValid(p)) {
        if (a < 0) a = g;
        b = g;
      }
    if (a >= 0 && b > a) {
      const Eigen::Vector3d d = joints[static_cast<size_t>(b)].position.col(p) -
                                joints[static_cast<size_t>(a)].position.col(p);
      const double speed = std::hypot(d.x(), d.z()) * rate_hz / (b - a);
      if (speed >= options_.min_speed_mps) {
        yaw[static_cast<size_t>(f)] = std::atan2(d.x(), d.z());
        continue;
      }
    }
    yaw[static_cast<size_t>(f)] = hipsYaw(joints[static_cast<size_t>(f)]);
  }
  return yaw;
}

void HeadingNormaliser::reset() {
  vx_ = vz_ = px_ = pz_ = 0.0;
  have_previous_ = have_yaw_ = false;
  last_yaw_ = 0.0;
}

double HeadingNormaliser::update(const JointFrame& j, double dt_s) {
  if (j.isValid(Joint::Pelvis) && dt_s > 0.0) {
    const Eigen::Vector3d p = j.at(Joint::Pelvis);
    if (have_previous_) {
      const double alpha = 1.0 - std::exp(-dt_s / options_.time_constant_s);
      vx_ += alpha * ((p.x() - px_) / dt_s - vx_);
      vz_ += alpha * ((p.z() - pz_) / dt_s - vz_);
    }
    px_ = p.x();
    pz_ = p.z();
    have_previous_ = true;
  } else {
    have_previous_ = false;  // do not difference across a dropout
  }
  double yaw = kNaN;
  if (std::hypot(vx_, vz_) >= options_.min_speed_mps) yaw = std::atan2(vx_, vz_);
  if (std::isnan(yaw)) yaw = hipsYaw(j);
  if (std::isnan(yaw) && have_yaw_) yaw = last_yaw_;
  if (!std::isnan(yaw)) {
    last_yaw_ = yaw;
    have_yaw_ = true;
  }
  return yaw;
}

void HeadingNormaliser::apply(JointFrame& j, double yaw) {
  const double ox = j.position(0, index(Joint::Pelvis));
  const double oz = j.position(2, index(Joint::Pelvis));
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (int k = 0; k < kLandmarkCount; ++k) {
    const double x = j.position(0, k) - ox, z = j.position(2, k) - oz;
    // Rotation by -yaw about +Y maps (sin yaw, 0, cos yaw) to (0, 0, 1).
    j.position(0, k) = c * x - s * z;
    j.position(2, k) = s * x + c * z;
  }
}

}  // namespace aspace::analysis
