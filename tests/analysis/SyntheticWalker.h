#pragma once
// A kinematic stick walker for unit tests: joint positions as closed-form functions of time, so
// expected angles and strike times are known. Labels are those of the cmu-asf preset (one marker
// per joint) plus heels. Units metres, internal frame (Y up) before `to_lab`.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "aspace/analysis/MarkerSequence.h"

namespace aspace::test {

struct SyntheticWalker {
  double speed = 1.2;        // m/s
  double stride_s = 1.1;     // right strike to right strike
  double yaw = 0.0;          // walking direction: atan2(dir.x, dir.z)
  Eigen::Matrix3d to_lab = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();

  static std::vector<std::string> labels() {
    return {"root",      "lhipjoint", "rhipjoint", "lfemur",   "rfemur",   "ltibia",
            "rtibia",    "thorax",    "lclavicle", "rclavicle", "lhumerus", "rhumerus",
            "lradius",   "rradius",   "head",      "lheel",    "rheel"};
  }
  double omega() const { return 2 * std::numbers::pi / stride_s; }
  // Sagittal thigh angle (forward positive) and leg angle of one side at time t.
  double thigh(double t, bool right) const { return 0.4 * std::sin(omega() * t + (right ? 0.0 : std::numbers::pi)); }
  double leg(double t, bool right) const {
    const double ph = omega() * t + (right ? 0.0 : std::numbers::pi);
    return thigh(t, right) - 0.35 * (1 + std::sin(ph - 1.2));
  }
  /// Heel distance in front of the pelvis (walker frame): the Zeni signal, closed form.
  double heelForward(double t, bool right) const {
    return 0.45 * std::sin(thigh(t, right)) + 0.45 * std::sin(leg(t, right)) - 0.05;
  }

  /// 17 points in the walker frame (x left, y up, z forward), pelvis travelling along z.
  std::vector<Eigen::Vector3d> joints(double t) const {
    const double w = omega();
    Eigen::Vector3d pelvis(0.02 * std::sin(w * t), 1.0 + 0.02 * std::cos(2 * w * t), speed * t);
    std::vector<Eigen::Vector3d> p(17);
    p[0] = pelvis;
    for (int side = 0; side < 2; ++side) {
      const bool right = side == 1;
      const double sx = right ? -1.0 : 1.0;
      const Eigen::Vector3d hip = pelvis + Eigen::Vector3d(0.1 * sx, -0.05, 0.0);
      const double a = thigh(t, right), b = leg(t, right);
      const Eigen::Vector3d knee = hip + 0.45 * Eigen::Vector3d(0.01 * sx, -std::cos(a), std::sin(a));
      const Eigen::Vector3d ankle = knee + 0.45 * Eigen::Vector3d(0.0, -std::cos(b), std::sin(b));
      p[1 + side] = hip;
      p[3 + side] = knee;
      p[5 + side] = ankle;
      p[15 + side] = ankle + Eigen::Vector3d(0.0, -0.05, -0.05);
    }
    const Eigen::Vector3d thorax = pelvis + Eigen::Vector3d(0.0, 0.5, 0.03 * std::sin(w * t));
    p[7] = thorax;
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 1 ? -1.0 : 1.0;
      const Eigen::Vector3d sh = thorax + Eigen::Vector3d(0.18 * sx, 0.0, 0.0);
      const double g = -0.3 * std::sin(w * t + (side == 1 ? 0.0 : std::numbers::pi));
      const Eigen::Vector3d el = sh + 0.3 * Eigen::Vector3d(0.02 * sx, -std::cos(g), std::sin(g));
      const Eigen::Vector3d wr = el + 0.25 * Eigen::Vector3d(0.0, -std::cos(g + 0.4), std::sin(g + 0.4));
      p[8 + side] = sh;
      p[10 + side] = el;
      p[12 + side] = wr;
    }
    p[14] = thorax + Eigen::Vector3d(0.0, 0.25, 0.02);
    return p;
  }

  /// `frames` frames at `rate_hz`, turned to `yaw`, then into lab coordinates.
  analysis::MarkerSequence sequence(double rate_hz, int frames) const {
    analysis::MarkerSequence s;
    s.labels = labels();
    s.rate_hz = rate_hz;
    s.resize(frames, static_cast<int>(s.labels.size()));
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (int f = 0; f < frames; ++f) {
      const auto p = joints(f / rate_hz);
      for (int m = 0; m < static_cast<int>(p.size()); ++m) s.setPosition(f, m, to_lab * (turn * p[m]) + offset);
    }
    return s;
  }
};

}  // namespace aspace::test
