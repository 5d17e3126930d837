#include "aspace/analysis/PostureExtractor.h"

#include <cmath>
#include <limits>

namespace aspace::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

PostureExtractor::PostureExtractor(MarkerSetBinding binding, Options options, double rate_hz)
    : binding_(std::move(binding)), options_(options), rate_hz_(rate_hz), heading_(options.heading) {
  joints_.position.setConstant(kNaN);
}

void PostureExtractor::toInternal(JointFrame& j) const {
  j.position = options_.to_internal * j.position;
}

double PostureExtractor::legLengthOf(const JointFrame& j) {
  double sum = 0.0;
  int sides = 0;
  const Joint chains[2][3] = {{Joint::LeftHip, Joint::LeftKnee, Joint::LeftAnkle},
                              {Joint::RightHip, Joint::RightKnee, Joint::RightAnkle}};
  for (const auto& c : chains) {
    if (!j.isValid(c[0]) || !j.isValid(c[1]) || !j.isValid(c[2])) continue;
    sum += (j.at(c[1]) - j.at(c[0])).norm() + (j.at(c[2]) - j.at(c[1])).norm();
    ++sides;
  }
  return sides ? sum / sides : kNaN;
}

double PostureExtractor::legLength() const {
  if (options_.leg_length_m > 0.0) return options_.leg_length_m;
  return leg_count_ ? leg_sum_ / static_cast<double>(leg_count_) : 0.0;
}

void PostureExtractor::reset() {
  heading_.reset();
  leg_sum_ = 0.0;
  leg_count_ = 0;
  joints_.position.setConstant(kNaN);
  joints_.valid = 0;
}

bool PostureExtractor::extract(const double* frame_xyz, double* posture) {
  binding_.computeJoints(frame_xyz, joints_);
  toInternal(joints_);
  if (options_.leg_length_m <= 0.0) {
    const double l = legLengthOf(joints_);
    if (std::isfinite(l)) {
      leg_sum_ += l;
      ++leg_count_;
    }
  }
  const double yaw = heading_.update(joints_, rate_hz_ > 0 ? 1.0 / rate_hz_ : 0.0);
  const double leg = legLength();
  const double u = leg > 0.0 && joints_.isValid(Joint::Pelvis)
                       ? joints_.position(1, index(Joint::Pelvis)) / leg
                       : kNaN;
  if (std::isnan(yaw)) {
    BodyModel::posture(JointFrame{joints_.position, 0}, u, options_.variant, posture);
    return false;
  }
  HeadingNormaliser::apply(joints_, yaw);
  return BodyModel::posture(joints_, u, options_.variant, posture);
}

PostureSequence PostureExtractor::extractAll(const MarkerSequence& markers) const {
  PostureSequence out;
  out.variant = options_.variant;
  out.rate_hz = markers.rate_hz;
  const int n = markers.frameCount();
  out.joints.resize(static_cast<size_t>(n));
  if (markers.markerCount() != binding_.markerCount()) {
    // A binding made for other labels cannot be applied: every frame is invalid.
    out.values.setConstant(n, postureSize(), kNaN);
    out.valid.assign(static_cast<size_t>(n), 0);
    out.yaw.assign(static_cast<size_t>(n), kNaN);
    for (auto& j : out.joints) j.position.setConstant(kNaN);
    return out;
  }
  double leg_sum = 0.0;
  long leg_count = 0;
  for (int f = 0; f < n; ++f) {
    JointFrame& j = out.joints[static_cast<size_t>(f)];
    binding_.computeJoints(markers.positions.row(f).data(), j);
    toInternal(j);
    const double l = legLengthOf(j);
    if (std::isfinite(l)) {
      leg_sum += l;
      ++leg_count;
    }
  }
  out.leg_length_m = options_.leg_length_m > 0.0 ? options_.leg_length_m
                     : leg_count             ? leg_sum / static_cast<double>(leg_count)
                                             : 0.0;
  out.yaw = heading_.headings(out.joints, markers.rate_hz);
  out.values.resize(n, postureSize());
  out.valid.assign(static_cast<size_t>(n), 0);
  for (int f = 0; f < n; ++f) {
    JointFrame& j = out.joints[static_cast<size_t>(f)];
    const double u = out.leg_length_m > 0.0 && j.isValid(Joint::Pelvis)
                         ? j.position(1, index(Joint::Pelvis)) / out.leg_length_m
                         : kNaN;
    const double yaw = out.yaw[static_cast<size_t>(f)];
    double* row = out.values.row(f).data();
    if (std::isnan(yaw)) {
      BodyModel::posture(JointFrame{j.position, 0}, u, options_.variant, row);
      continue;
    }
    HeadingNormaliser::apply(j, yaw);
    out.valid[static_cast<size_t>(f)] = BodyModel::posture(j, u, options_.variant, row) ? 1 : 0;
  }
  return out;
}

}  // namespace aspace::analysis
