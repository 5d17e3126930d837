#include "aspace/analysis/Joint.h"

#include <array>

namespace aspace::analysis {

namespace {
constexpr std::array<std::string_view, kLandmarkCount> kNames = {
    "pelvis",         "left_hip",       "right_hip",   "left_knee",   "right_knee",  "left_ankle",
    "right_ankle",    "thorax",         "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
    "left_wrist",     "right_wrist",    "head",        "left_heel",   "right_heel"};
}

std::string_view jointName(int joint) {
  if (joint < 0 || joint >= kLandmarkCount) return {};
  return kNames[static_cast<size_t>(joint)];
}

int jointFromName(std::string_view name) {
  for (int j = 0; j < kLandmarkCount; ++j)
    if (kNames[static_cast<size_t>(j)] == name) return j;
  return -1;
}

}  // namespace aspace::analysis
