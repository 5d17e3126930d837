#include "aspace/analysis/SkeletonKinematics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

namespace aspace::analysis {
namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();

Eigen::Matrix3d rotationAt(const SkeletonKinematics::Rotations& q, int frame, int marker) {
  const auto c = q.block<1, 4>(frame, 4 * marker);
  return Eigen::Quaterniond(c(0), c(1), c(2), c(3)).normalized().toRotationMatrix();
}

}  // namespace

const std::vector<SkeletonLayout>& SkeletonKinematics::layouts() {
  // AMC points are bone ends (lhipjoint ends at the hip centre, lfemur at the knee...), each with its
  // bone's rotation; BVH points are joint origins, each with the rotation of the segment it starts.
  static const std::vector<SkeletonLayout> all = {
      {"cmu-asf", "root", {"lhipjoint", "rhipjoint"}, {"lfemur", "rfemur"}, {"ltibia", "rtibia"}, {"lfoot", "rfoot"},
       {"lfemur", "rfemur"}, {"ltibia", "rtibia"}, {"lfoot", "rfoot"}},
      {"cmu-bvh", "Hips", {"LeftHip", "RightHip"}, {"LeftKnee", "RightKnee"}, {"LeftAnkle", "RightAnkle"},
       {"LeftToe", "RightToe"}, {"LeftHip", "RightHip"}, {"LeftKnee", "RightKnee"}, {"LeftAnkle", "RightAnkle"}},
      {"cmu-bvh-upleg", "Hips", {"LeftUpLeg", "RightUpLeg"}, {"LeftLeg", "RightLeg"}, {"LeftFoot", "RightFoot"},
       {"LeftToeBase", "RightToeBase"}, {"LeftUpLeg", "RightUpLeg"}, {"LeftLeg", "RightLeg"}, {"LeftFoot", "RightFoot"}},
  };
  return all;
}

SkeletonKinematics& SkeletonKinematics::compute(const MarkerSequence& markers, const Rotations& rotations,
                                                const RestPositions& rest) {
  const int F = markers.frameCount(), M = markers.markerCount();
  angles_.setConstant(F, kClinicalChannelCount, nan_value);
  notes_.clear();
  layout_.clear();
  for (auto& u : unavailable_) u.clear();
  if (rotations.rows() != F || rotations.cols() != 4 * M || rest.rows() != M) {
    status_ = Status::NoRotations;
    for (auto& u : unavailable_) u = "the recording carries no joint rotations (a skeleton format is needed)";
    return *this;
  }
  const SkeletonLayout* layout = nullptr;
  for (const auto& l : layouts())
    if (markers.indexOf(l.pelvis) >= 0 && markers.indexOf(l.hip[0]) >= 0 && markers.indexOf(l.hip[1]) >= 0 &&
        markers.indexOf(l.knee[0]) >= 0 && markers.indexOf(l.knee[1]) >= 0) {
      layout = &l;
      break;
    }
  if (!layout) {
    status_ = Status::UnknownSkeleton;
    for (auto& u : unavailable_) u = "no known skeleton layout (CMU ASF or BVH joint names) among the labels";
    return *this;
  }
  layout_ = layout->name;
  const int pelvis = markers.indexOf(layout->pelvis);
  struct Leg {
    int hip, knee, ankle, toe, thigh, shank, foot;
  };
  std::array<Leg, 2> leg;
  for (int s = 0; s < 2; ++s)
    leg[s] = {markers.indexOf(layout->hip[s]),   markers.indexOf(layout->knee[s]),  markers.indexOf(layout->ankle[s]),
              markers.indexOf(layout->toe[s]),   markers.indexOf(layout->thigh[s]), markers.indexOf(layout->shank[s]),
              markers.indexOf(layout->foot[s])};

  // Rest pose: left-right axis between the hips, up from the ankles (or knees) to the hips.
  const auto restAt = [&](int m) -> Eigen::Vector3d { return rest.row(m).transpose(); };
  const Eigen::Vector3d restY = (restAt(leg[0].hip) - restAt(leg[1].hip)).normalized();
  const bool ankles = leg[0].ankle >= 0 && leg[1].ankle >= 0;
  Eigen::Vector3d restUp = 0.5 * (restAt(leg[0].hip) + restAt(leg[1].hip)) -
                           0.5 * (ankles ? restAt(leg[0].ankle) + restAt(leg[1].ankle) : restAt(leg[0].knee) + restAt(leg[1].knee));
  restUp -= restUp.dot(restY) * restY;
  if (!(restUp.norm() > 1e-9) || !restY.allFinite()) {
    status_ = Status::UnknownSkeleton;
    for (auto& u : unavailable_) u = "the rest pose has no upright pelvis (hips coincide or lie above each other)";
    return *this;
  }
  restUp.normalize();
  Eigen::Matrix3d pelvisRest;
  pelvisRest << restY.cross(restUp), restY, restUp;

  // Static foot offsets from the rest pose, as Plug-in Gait takes them from a static trial.
  std::array<double, 2> plantarFlexion{0.0, 0.0}, rotationOffset{0.0, 0.0}, rollOffset{0.0, 0.0};
  const auto correctFoot = [&](const Eigen::Matrix3d& foot, int s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    return rotateAboutOwnAxis(
        rotateAboutOwnAxis(rotateAboutOwnAxis(foot, 1, -plantarFlexion[s]), 2, -sign * rotationOffset[s]), 0, rollOffset[s]);
  };
  std::array<bool, 2> hasShank{}, hasFoot{};
  for (int s = 0; s < 2; ++s) {
    const Leg& l = leg[s];
    const std::string side = s == 0 ? "left" : "right";
    const int hipJ = s == 0 ? static_cast<int>(ClinicalJoint::LeftHip) : static_cast<int>(ClinicalJoint::RightHip);
    if (l.thigh < 0) unavailable_[hipJ] = "no thigh rotation (" + layout->thigh[s] + ")";
    hasShank[s] = l.ankle >= 0 && l.shank >= 0;
    if (!hasShank[s]) unavailable_[hipJ + 1] = "missing " + layout->ankle[s];
    hasFoot[s] = hasShank[s] && l.toe >= 0 && l.foot >= 0;
    if (!hasFoot[s]) {
      unavailable_[hipJ + 2] = "missing " + layout->toe[s];
      unavailable_[static_cast<int>(s == 0 ? ClinicalJoint::LeftFoot : ClinicalJoint::RightFoot)] = "missing " + layout->toe[s];
      continue;
    }
    const auto shankRest = frameFromZY(restAt(l.knee) - restAt(l.ankle), restY);
    const auto footRest = frameFromXY(restAt(l.toe) - restAt(l.ankle), restY);
    if (!shankRest || !footRest) continue;
    SegmentFrames rf;
    rf.set(s == 0 ? SegmentFrames::LeftShank : SegmentFrames::RightShank, *shankRest);
    const double sign = s == 0 ? 1.0 : -1.0;
    const double radians = std::numbers::pi / 180.0;
    double out[kClinicalChannelCount];
    // Fixed point: each offset is taken after the ones before it (the sequence couples flexion and
    // rotation); the roll about the foot's long axis is the sequence's last angle, so it adds exactly.
    // A skeleton's foot has a lateral axis of its own, so unlike Plug-in Gait its roll is zeroed too.
    const int base = s == 0 ? 0 : 9;
    for (int iteration = 0; iteration < 4; ++iteration) {
      rf.set(s == 0 ? SegmentFrames::LeftFoot : SegmentFrames::RightFoot, correctFoot(*footRest, s));
      clinicalAngles(rf, out);
      plantarFlexion[s] -= out[base + 6] * radians;
      rotationOffset[s] -= out[base + 8] * radians;
      rollOffset[s] -= sign * out[base + 7] * radians;
    }
    char buf[220];
    std::snprintf(buf, sizeof buf,
                  "%s foot: the rest pose is the static calibration (offsets: plantarflexion %.1f deg, rotation %.1f deg, "
                  "roll %.1f deg)",
                  side.c_str(), plantarFlexion[s] / radians, rotationOffset[s] / radians, rollOffset[s] / radians);
    notes_.push_back(buf);
  }
  notes_.push_back("pelvis angles are relative to the rest pose's pelvis (no anatomical landmarks: ASIS/PSIS tilt unknown)");

  std::vector<SegmentFrames> frames(static_cast<std::size_t>(F));
  Eigen::MatrixX3d origin = Eigen::MatrixX3d::Constant(F, 3, nan_value), forward = origin;
  const auto pos = [&](int m, int f) -> std::optional<Eigen::Vector3d> {
    if (m < 0 || markers.isMissing(f, m)) return std::nullopt;
    return markers.position(f, m);
  };
  for (int f = 0; f < F; ++f) {
    SegmentFrames& sf = frames[static_cast<std::size_t>(f)];
    const auto root = pos(pelvis, f);
    if (!root) continue;
    const Eigen::Matrix3d p = rotationAt(rotations, f, pelvis) * pelvisRest;
    sf.set(SegmentFrames::Pelvis, p);
    origin.row(f) = root->transpose();
    forward.row(f) = p.col(0).transpose();
    for (int s = 0; s < 2; ++s) {
      const Leg& l = leg[s];
      const auto hip = pos(l.hip, f), knee = pos(l.knee, f);
      if (!hip || !knee || l.thigh < 0) continue;
      if (const auto thigh = frameFromZY(*hip - *knee, rotationAt(rotations, f, l.thigh) * restY))
        sf.set(s == 0 ? SegmentFrames::LeftThigh : SegmentFrames::RightThigh, *thigh);
      const auto ankle = pos(l.ankle, f);
      if (!hasShank[s] || !ankle) continue;
      const auto shank = frameFromZY(*knee - *ankle, rotationAt(rotations, f, l.shank) * restY);
      if (!shank) continue;
      sf.set(s == 0 ? SegmentFrames::LeftShank : SegmentFrames::RightShank, *shank);
      sf.set(s == 0 ? SegmentFrames::LeftKneeShank : SegmentFrames::RightKneeShank, *shank);
      const auto toe = pos(l.toe, f);
      if (!hasFoot[s] || !toe) continue;
      if (const auto foot = frameFromXY(*toe - *ankle, rotationAt(rotations, f, l.foot) * restY))
        sf.set(s == 0 ? SegmentFrames::LeftFoot : SegmentFrames::RightFoot, correctFoot(*foot, s));
    }
  }
  const auto progression = progressionFrame(origin, forward, restUp, false);
  if (!progression) {
    status_ = Status::UnknownSkeleton;
    for (auto& u : unavailable_)
      if (u.empty()) u = "no frame with the pelvis";
    return *this;
  }
  for (int f = 0; f < F; ++f) {
    frames[static_cast<std::size_t>(f)].progression = *progression;
    Eigen::Matrix<double, 1, kClinicalChannelCount> row;
    clinicalAngles(frames[static_cast<std::size_t>(f)], row.data());
    angles_.row(f) = row;
  }
  // A joint the skeleton gives fewer degrees of freedom (CMU knees: flexion only) reads constant there.
  for (int c = 0; c < kClinicalChannelCount; ++c) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int f = 0; f < F; ++f)
      if (std::isfinite(angles_(f, c))) lo = std::min(lo, angles_(f, c)), hi = std::max(hi, angles_(f, c));
    if (hi >= lo && hi - lo < 1e-6)
      notes_.push_back(std::string(clinicalChannelName(c)) + " is constant: the skeleton gives the joint no such freedom");
  }
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
