#include "aspace/acquisition/BvhHierarchy.h"

#include <numbers>

#include "aspace/acquisition/ForwardKinematics.h"
#include "aspace/acquisition/TextParsing.h"

namespace aspace::acquisition {
namespace {

bool channelOf(std::string_view token, BvhHierarchy::Channel& c) {
  using C = BvhHierarchy::Channel;
  static const std::pair<const char*, C> kNames[] = {{"Xposition", C::Xposition}, {"Yposition", C::Yposition},
                                                     {"Zposition", C::Zposition}, {"Xrotation", C::Xrotation},
                                                     {"Yrotation", C::Yrotation}, {"Zrotation", C::Zrotation}};
  for (const auto& [name, value] : kNames)
    if (equalsIgnoreCase(token, name)) {
      c = value;
      return true;
    }
  return false;
}

}  // namespace

std::size_t BvhHierarchy::parse(const TextLines& lines, std::size_t first) {
  joints_.clear();
  channel_count_ = 0;
  std::vector<int> open;  // joints whose '{' is open; explicit stack, no recursion
  int pendingJoint = -1;  // declared, waiting for its '{'
  bool sawRoot = false;
  for (std::size_t i = first + 1; i < lines.size(); ++i) {
    const auto t = splitWhitespace(lines.line(i));
    if (t.empty()) continue;
    const std::string_view key = t[0];
    if (key == "ROOT" || key == "JOINT" || key == "End") {
      if (pendingJoint >= 0) lines.fail(i, "expected '{' after " + joints_[pendingJoint].name + ", found " + quoted(key));
      const bool endSite = key == "End";
      if (key == "ROOT") {
        if (sawRoot) lines.fail(i, "a second ROOT; one skeleton per file is supported");
        if (!open.empty()) lines.fail(i, "ROOT inside another joint");
        sawRoot = true;
      } else if (open.empty()) {
        lines.fail(i, "expected " + std::string(endSite ? "End Site" : "JOINT") + " inside a joint's braces");
      }
      if (endSite && (t.size() < 2 || t[1] != "Site")) lines.fail(i, "expected 'End Site', found " + quoted(lines.line(i)));
      if (!endSite && t.size() < 2) lines.fail(i, "expected a joint name after " + std::string(key));
      if (!open.empty() && joints_[open.back()].end_site) lines.fail(i, "an End Site cannot have children");
      Joint j;
      j.parent = open.empty() ? -1 : open.back();
      j.end_site = endSite;
      j.name = endSite ? joints_[j.parent].name + "_end" : std::string(t[1]);
      j.first_value = channel_count_;
      joints_.push_back(std::move(j));
      pendingJoint = static_cast<int>(joints_.size()) - 1;
      // Some exporters put the brace on the same line.
      if (t.back() == "{" && t.size() > 2) {
        open.push_back(pendingJoint);
        pendingJoint = -1;
      }
    } else if (key == "{") {
      if (pendingJoint < 0) lines.fail(i, "unexpected '{' without a ROOT, JOINT or End Site before it");
      open.push_back(pendingJoint);
      pendingJoint = -1;
    } else if (key == "}") {
      if (pendingJoint >= 0) lines.fail(i, "expected '{' after " + joints_[pendingJoint].name + ", found '}'");
      if (open.empty()) lines.fail(i, "unbalanced '}'");
      open.pop_back();
    } else if (key == "OFFSET") {
      if (open.empty()) lines.fail(i, "OFFSET outside a joint");
      if (t.size() != 4) lines.fail(i, "expected 3 OFFSET values, found " + std::to_string(t.size() - 1));
      Joint& j = joints_[open.back()];
      for (int a = 0; a < 3; ++a) j.offset[a] = lines.toDouble(i, t[a + 1], "OFFSET of " + j.name);
    } else if (key == "CHANNELS") {
      if (open.empty()) lines.fail(i, "CHANNELS outside a joint");
      Joint& j = joints_[open.back()];
      if (j.end_site) lines.fail(i, "an End Site has no CHANNELS");
      if (!j.channels.empty()) lines.fail(i, "second CHANNELS line for " + j.name);
      if (t.size() < 2) lines.fail(i, "expected a channel count after CHANNELS");
      const long long n = lines.toInteger(i, t[1], "the CHANNELS count");
      if (n < 0 || n > 6) lines.fail(i, "expected 0 to 6 channels, found " + std::to_string(n));
      if (static_cast<long long>(t.size()) - 2 != n)
        lines.fail(i, "CHANNELS says " + std::to_string(n) + " channels, found " + std::to_string(t.size() - 2) + " names");
      for (long long k = 0; k < n; ++k) {
        Channel c;
        if (!channelOf(t[2 + k], c))
          lines.fail(i, "expected a channel name (Xposition ... Zrotation), found " + quoted(t[2 + k]));
        j.channels.push_back(c);
      }
      // Channels are stored per joint in declaration order; CHANNELS follows OFFSET before any child,
      // so the running count is this joint's first value only if no child came first.
      if (open.back() != static_cast<int>(joints_.size()) - 1)
        lines.fail(i, "CHANNELS of " + j.name + " after its child joints");
      j.first_value = channel_count_;
      channel_count_ += static_cast<int>(n);
    } else if (key == "MOTION") {
      if (!sawRoot) lines.fail(i, "expected a ROOT joint before MOTION");
      if (!open.empty() || pendingJoint >= 0) lines.fail(i, "MOTION before the hierarchy's braces are closed");
      return i;
    } else {
      lines.fail(i, "expected ROOT, JOINT, End Site, OFFSET, CHANNELS, braces or MOTION, found " + quoted(key));
    }
  }
  lines.failFile("truncated: no MOTION section after the HIERARCHY");
}

void BvhHierarchy::pose(const double* values, std::vector<Eigen::Vector3d>& positions,
                        std::vector<Eigen::Matrix3d>& rotations) const {
  constexpr double kToRadians = std::numbers::pi / 180.0;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    Eigen::Matrix3d rotation = joint.parent < 0 ? Eigen::Matrix3d::Identity() : rotations[joint.parent];
    Eigen::Vector3d position =
        joint.parent < 0 ? joint.offset : Eigen::Vector3d(positions[joint.parent] + rotation * joint.offset);
    const double* v = values + joint.first_value;
    for (std::size_t k = 0; k < joint.channels.size(); ++k) {
      switch (joint.channels[k]) {
        case Channel::Xposition: position += rotation * Eigen::Vector3d(v[k], 0, 0); break;
        case Channel::Yposition: position += rotation * Eigen::Vector3d(0, v[k], 0); break;
        case Channel::Zposition: position += rotation * Eigen::Vector3d(0, 0, v[k]); break;
        case Channel::Xrotation: rotation = rotation * elementaryRotation(0, v[k] * kToRadians); break;
        case Channel::Yrotation: rotation = rotation * elementaryRotation(1, v[k] * kToRadians); break;
        case Channel::Zrotation: rotation = rotation * elementaryRotation(2, v[k] * kToRadians); break;
      }
    }
    positions[j] = position;
    rotations[j] = rotation;
  }
}

}  // namespace aspace::acquisition
