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

// The first known layout whose pelvis, hips and knees are all among the labels.
const SkeletonLayout* skFindLayout(const MarkerSequence& markers, const std::vector<SkeletonLayout>& layouts) {
  for (const auto& l : layouts)
    if (markers.indexOf(l.pelvis) >= 0 && markers.indexOf(l.hip[0]) >= 0 && markers.indexOf(l.hip[1]) >= 0 &&
        markers.indexOf(l.knee[0]) >= 0 && markers.indexOf(l.knee[1]) >= 0)
      return &l;
  return nullptr;
}

// One leg's points and rotations (marker indices, -1 where the layout's name is absent).
struct SkLeg {
  int hip, knee, ankle, toe, thigh, shank, foot;
};

std::array<SkLeg, 2> skLegs(const MarkerSequence& markers, const SkeletonLayout& layout) {
  std::array<SkLeg, 2> leg;
  for (int s = 0; s < 2; ++s)
    leg[s] = {markers.indexOf(layout.hip[s]),   markers.indexOf(layout.knee[s]),  markers.indexOf(layout.ankle[s]),
              markers.indexOf(layout.toe[s]),   markers.indexOf(layout.thigh[s]), markers.indexOf(layout.shank[s]),
              markers.indexOf(layout.foot[s])};
  return leg;
}

// Rest pose: left-right axis between the hips, up from the ankles (or knees) to the hips.
struct SkRestPelvis {
  Eigen::Vector3d y, up;
  Eigen::Matrix3d axes;
};

std::optional<SkRestPelvis> skRestPelvis(const SkeletonKinematics::RestPositions& rest, const std::array<SkLeg, 2>& leg) {
  const auto restAt = [&](int m) -> Eigen::Vector3d { return rest.row(m).transpose(); };
  SkRestPelvis r;
  r.y = (restAt(leg[0].hip) - restAt(leg[1].hip)).normalized();
  const bool ankles = leg[0].ankle >= 0 && leg[1].ankle >= 0;
  r.up = 0.5 * (restAt(leg[0].hip) + restAt(leg[1].hip)) -
         0.5 * (ankles ? restAt(leg[0].ankle) + restAt(leg[1].ankle) : restAt(leg[0].knee) + restAt(leg[1].knee));
  r.up -= r.up.dot(r.y) * r.y;
  if (!(r.up.norm() > 1e-9) || !r.y.allFinite()) return std::nullopt;
  r.up.normalize();
  r.axes << r.y.cross(r.up), r.y, r.up;
  return r;
}

// Static foot offsets from the rest pose, as Plug-in Gait takes them from a static trial.
struct SkFootOffsets {
  std::array<double, 2> plantarFlexion{0.0, 0.0}, rotation{0.0, 0.0}, roll{0.0, 0.0};
  Eigen::Matrix3d correct(const Eigen::Matrix3d& foot, int s) const {
    const double sign = s == 0 ? 1.0 : -1.0;
    return rotateAboutOwnAxis(rotateAboutOwnAxis(rotateAboutOwnAxis(foot, 1, -plantarFlexion[s]), 2, -sign * rotation[s]),
                              0, roll[s]);
  }
};

// One side's offsets, so that the corrected rest foot reads zero; returns the note that states them.
std::string skCalibrateFoot(SkFootOffsets& offsets, int s, const Eigen::Matrix3d& shankRest,
                            const Eigen::Matrix3d& footRest) {
  SegmentFrames rf;
  rf.set(s == 0 ? SegmentFrames::LeftShank : SegmentFrames::RightShank, shankRest);
  const double sign = s == 0 ? 1.0 : -1.0;
  const double radians = std::numbers::pi / 180.0;
  double out[kClinicalChannelCount];
  // Fixed point: each offset is taken after the ones before it (the sequence couples flexion and
  // rotation); the roll about the foot's long axis is the sequence's last angle, so it adds exactly.
  // A skeleton's foot has a lateral axis of its own, so unlike Plug-in Gait its roll is zeroed too.
  const int base = s == 0 ? 0 : 9;
  for (int iteration = 0; iteration < 4; ++iteration) {
    rf.set(s == 0 ? SegmentFrames::LeftFoot : SegmentFrames::RightFoot, offsets.correct(footRest, s));
    clinicalAngles(rf, out);
    offsets.plantarFlexion[s] -= out[base + 6] * radians;
    offsets.rotation[s] -= out[base + 8] * radians;
    offsets.roll[s] -= sign * out[base + 7] * radians;
  }
  char buf[220];
  std::snprintf(buf, sizeof buf,
                "%s foot: the rest pose is the static calibration (offsets: plantarflexion %.1f deg, rotation %.1f deg, "
                "roll %.1f deg)",
                s == 0 ? "left" : "right", offsets.plantarFlexion[s] / radians, offsets.rotation[s] / radians,
                offsets.roll[s] / radians);
  return buf;
}

// Which of a side's joints the layout can give (the thigh needs its rotation, the knee the ankle,
// the ankle and foot the toe); the others' reasons in `unavailable`.
void skSideAvailability(const SkLeg& l, const SkeletonLayout& layout, int s,
                        std::array<std::string, kClinicalJointCount>& unavailable, bool& hasShank, bool& hasFoot) {
  const int hipJ = s == 0 ? static_cast<int>(ClinicalJoint::LeftHip) : static_cast<int>(ClinicalJoint::RightHip);
  if (l.thigh < 0) unavailable[hipJ] = "no thigh rotation (" + layout.thigh[s] + ")";
  hasShank = l.ankle >= 0 && l.shank >= 0;
  if (!hasShank) unavailable[hipJ + 1] = "missing " + layout.ankle[s];
  hasFoot = hasShank && l.toe >= 0 && l.foot >= 0;
  if (!hasFoot) {
    unavailable[hipJ + 2] = "missing " + layout.toe[s];
    unavailable[static_cast<int>(s == 0 ? ClinicalJoint::LeftFoot : ClinicalJoint::RightFoot)] = "missing " + layout.toe[s];
  }
}

std::optional<Eigen::Vector3d> skPointAt(const MarkerSequence& markers, int m, int f) {
  if (m < 0 || markers.isMissing(f, m)) return std::nullopt;
  return markers.position(f, m);
}

// One leg's thigh, shank and foot frames at frame f: each segment's long axis from its points, its
// lateral axis the rest pose's turned by the segment's rotation; stops at the first missing point.
void skLegFramesAt(const MarkerSequence& markers, const SkeletonKinematics::Rotations& rotations, const SkLeg& l, int s,
                   int f, const Eigen::Vector3d& restY, bool hasShank, bool hasFoot, const SkFootOffsets& offsets,
                   SegmentFrames& sf) {
  const auto hip = skPointAt(markers, l.hip, f), knee = skPointAt(markers, l.knee, f);
  if (!hip || !knee || l.thigh < 0) return;
  if (const auto thigh = frameFromZY(*hip - *knee, rotationAt(rotations, f, l.thigh) * restY))
    sf.set(s == 0 ? SegmentFrames::LeftThigh : SegmentFrames::RightThigh, *thigh);
  const auto ankle = skPointAt(markers, l.ankle, f);
  if (!hasShank || !ankle) return;
  const auto shank = frameFromZY(*knee - *ankle, rotationAt(rotations, f, l.shank) * restY);
  if (!shank) return;
  sf.set(s == 0 ? SegmentFrames::LeftShank : SegmentFrames::RightShank, *shank);
  sf.set(s == 0 ? SegmentFrames::LeftKneeShank : SegmentFrames::RightKneeShank, *shank);
  const auto toe = skPointAt(markers, l.toe, f);
  if (!hasFoot || !toe) return;
  if (const auto foot = frameFromXY(*toe - *ankle, rotationAt(rotations, f, l.foot) * restY))
    sf.set(s == 0 ? SegmentFrames::LeftFoot : SegmentFrames::RightFoot, offsets.correct(*foot, s));
}

// A joint the skeleton gives fewer degrees of freedom (CMU knees: flexion only) reads constant there.
void skNoteConstantChannels(const Eigen::MatrixXd& angles, std::vector<std::string>& notes) {
  for (int c = 0; c < kClinicalChannelCount; ++c) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int f = 0; f < angles.rows(); ++f)
      if (std::isfinite(angles(f, c))) lo = std::min(lo, angles(f, c)), hi = std::max(hi, angles(f, c));
    if (hi >= lo && hi - lo < 1e-6)
      notes.push_back(std::string(clinicalChannelName(c)) + " is constant: the skeleton gives the joint no such freedom");
  }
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
  const auto refuse = [this](Status s, const std::string& why) -> SkeletonKinematics& {
    status_ = s;
    for (auto& u : unavailable_) u = why;
    return *this;
  };
  if (rotations.rows() != F || rotations.cols() != 4 * M || rest.rows() != M)
    return refuse(Status::NoRotations, "the recording carries no joint rotations (a skeleton format is needed)");
  const SkeletonLayout* layout = skFindLayout(markers, layouts());
  if (!layout) return refuse(Status::UnknownSkeleton, "no known skeleton layout (CMU ASF or BVH joint names) among the labels");
  layout_ = layout->name;
  const int pelvis = markers.indexOf(layout->pelvis);
  const std::array<SkLeg, 2> leg = skLegs(markers, *layout);
  const auto restPelvis = skRestPelvis(rest, leg);
  if (!restPelvis)
    return refuse(Status::UnknownSkeleton, "the rest pose has no upright pelvis (hips coincide or lie above each other)");
  const Eigen::Vector3d& restY = restPelvis->y;

  SkFootOffsets offsets;
  std::array<bool, 2> hasShank{}, hasFoot{};
  for (int s = 0; s < 2; ++s) {
    skSideAvailability(leg[s], *layout, s, unavailable_, hasShank[s], hasFoot[s]);
    if (!hasFoot[s]) continue;
    const SkLeg& l = leg[s];
    const auto shankRest = frameFromZY(rest.row(l.knee).transpose() - rest.row(l.ankle).transpose(), restY);
    const auto footRest = frameFromXY(rest.row(l.toe).transpose() - rest.row(l.ankle).transpose(), restY);
    if (shankRest && footRest) notes_.push_back(skCalibrateFoot(offsets, s, *shankRest, *footRest));
  }
  notes_.push_back("pelvis angles are relative to the rest pose's pelvis (no anatomical landmarks: ASIS/PSIS tilt unknown)");

  std::vector<SegmentFrames> frames(static_cast<std::size_t>(F));
  Eigen::MatrixX3d origin = Eigen::MatrixX3d::Constant(F, 3, nan_value), forward = origin;
  for (int f = 0; f < F; ++f) {
    SegmentFrames& sf = frames[static_cast<std::size_t>(f)];
    const auto root = skPointAt(markers, pelvis, f);
    if (!root) continue;
    const Eigen::Matrix3d p = rotationAt(rotations, f, pelvis) * restPelvis->axes;
    sf.set(SegmentFrames::Pelvis, p);
    origin.row(f) = root->transpose();
    forward.row(f) = p.col(0).transpose();
    for (int s = 0; s < 2; ++s) skLegFramesAt(markers, rotations, leg[s], s, f, restY, hasShank[s], hasFoot[s], offsets, sf);
  }
  const auto progression = progressionFrame(origin, forward, restPelvis->up, false);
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
  skNoteConstantChannels(angles_, notes_);
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
