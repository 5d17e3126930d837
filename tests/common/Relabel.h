#pragma once
// Relabelled copies of real files, made by the tests: other labs' and tools' naming of the same
// markers or bones (Nexus subject prefixes, MotionBuilder / Mixamo / Biped skeletons, Motive and
// CAST marker names), where no real file of that lab or tool is at hand (docs/body-model.md, "Rigs and protocols checked").
#include <cctype>
#include <map>
#include <string>

#include "aspace/acquisition/Recording.h"

namespace aspace::testing {

/// Replaces every whitespace-separated token of `text` found in `names` (exact match), keeping the
/// rest of the text byte for byte: renames ASF bones, AMC bone lines and BVH joints.
inline std::string renameTokens(const std::string& text, const std::map<std::string, std::string>& names) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  std::size_t i = 0;
  while (i < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      out.push_back(text[i++]);
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    const std::string token = text.substr(i, j - i);
    const auto it = names.find(token);
    out += it == names.end() ? token : it->second;
    i = j;
  }
  return out;
}

/// CMU ASF bone names as the CMU MotionBuilder conversions name the same segments (MotionBuilder /
/// Vicon Blade style): lfemur -> LeftUpLeg, thorax -> Spine1, lclavicle -> LeftShoulder, ...
inline std::map<std::string, std::string> cmuToMotionBuilderBones() {
  std::map<std::string, std::string> m = {{"lowerback", "LowerBack"}, {"upperback", "Spine"}, {"thorax", "Spine1"},
                                          {"lowerneck", "Neck"},      {"upperneck", "Neck1"}, {"head", "Head"}};
  for (const auto& [side, word] : {std::pair<std::string, std::string>{"l", "Left"}, {"r", "Right"}}) {
    const std::string s = side == "l" ? "L" : "R";
    m[side + "hipjoint"] = s + "HipJoint";
    m[side + "femur"] = word + "UpLeg";
    m[side + "tibia"] = word + "Leg";
    m[side + "foot"] = word + "Foot";
    m[side + "toes"] = word + "ToeBase";
    m[side + "clavicle"] = word + "Shoulder";
    m[side + "humerus"] = word + "Arm";
    m[side + "radius"] = word + "ForeArm";
    m[side + "wrist"] = word + "Hand";
    m[side + "hand"] = word + "FingerBase";
    m[side + "fingers"] = word + "HandIndex1";
    m[side + "thumb"] = s + "Thumb";
  }
  return m;
}

/// 131_01.bvh's Biovision-style joints (LeftHip, LeftKnee, LeftCollar, LeftShoulder, ...) as a
/// Mixamo rig names them (with the "mixamorig:" prefix when `prefix`).
inline std::map<std::string, std::string> biovisionToMixamoJoints(const std::string& prefix) {
  std::map<std::string, std::string> m = {{"Hips", "Hips"},         {"lowerback", "Spine"}, {"Chest", "Spine1"},
                                          {"Chest2", "Spine2"},     {"lowerneck", "Neck"},  {"Neck", "Neck1"},
                                          {"Head", "Head"}};
  for (const std::string word : {"Left", "Right"}) {
    const std::string s = word.substr(0, 1);
    m[s + "HipJoint"] = word + "HipJoint";
    m[word + "Hip"] = word + "UpLeg";
    m[word + "Knee"] = word + "Leg";
    m[word + "Ankle"] = word + "Foot";
    m[word + "Toe"] = word + "ToeBase";
    m[word + "Collar"] = word + "Shoulder";
    m[word + "Shoulder"] = word + "Arm";
    m[word + "Elbow"] = word + "ForeArm";
    m[word + "Wrist"] = word + "Hand";
  }
  for (auto& [from, to] : m) to = prefix + to;
  return m;
}

/// The same joints as a 3ds Max Biped (Truebones-style BVH) names them: Bip01_L_Thigh, ...
inline std::map<std::string, std::string> biovisionToBipedJoints() {
  std::map<std::string, std::string> m = {{"Hips", "Bip01_Pelvis"}, {"lowerback", "Bip01_Spine"}, {"Chest", "Bip01_Spine1"},
                                          {"Chest2", "Bip01_Spine2"}, {"lowerneck", "Bip01_Neck"}, {"Neck", "Bip01_Neck1"},
                                          {"Head", "Bip01_Head"}};
  for (const std::string word : {"Left", "Right"}) {
    const std::string s = word.substr(0, 1);
    m[word + "Hip"] = "Bip01_" + s + "_Thigh";
    m[word + "Knee"] = "Bip01_" + s + "_Calf";
    m[word + "Ankle"] = "Bip01_" + s + "_Foot";
    m[word + "Toe"] = "Bip01_" + s + "_Toe0";
    m[word + "Collar"] = "Bip01_" + s + "_Clavicle";
    m[word + "Shoulder"] = "Bip01_" + s + "_UpperArm";
    m[word + "Elbow"] = "Bip01_" + s + "_Forearm";
    m[word + "Wrist"] = "Bip01_" + s + "_Hand";
  }
  return m;
}

/// A copy of `r` with every label passed through `rename`.
template <class F>
acquisition::Recording relabelled(acquisition::Recording r, F rename) {
  for (auto& l : r.markers.labels) l = rename(l);
  return r;
}

/// Two subjects in one recording, as Nexus writes a trial of two labelled subjects: `r`'s markers
/// as "A:label" and the same walk `offset_m` aside (lab y) as "B:label".
inline acquisition::Recording twoSubjects(const acquisition::Recording& r, double offset_m = 2.0) {
  acquisition::Recording two = relabelled(r, [](const std::string& l) { return "A:" + l; });
  const int n = r.markers.markerCount();
  two.subject.clear();
  two.markers.labels.resize(2 * static_cast<std::size_t>(n));
  two.markers.positions.conservativeResize(Eigen::NoChange, 6 * n);
  two.markers.missing.conservativeResize(Eigen::NoChange, 2 * n);
  two.markers.residual.resize(0, 0);
  for (int m = 0; m < n; ++m) {
    two.markers.labels[static_cast<std::size_t>(n + m)] = "B:" + r.markers.labels[static_cast<std::size_t>(m)];
    two.markers.missing.col(n + m) = r.markers.missing.col(m);
    two.markers.positions.middleCols(3 * (n + m), 3) = r.markers.positions.middleCols(3 * m, 3);
    two.markers.positions.col(3 * (n + m) + 1).array() += offset_m;
  }
  return two;
}

}  // namespace aspace::testing
