#pragma once
// BvhReader — Biovision Hierarchy motion files: forward kinematics of the HIERARCHY for every
// MOTION frame; each joint's global position becomes a marker labelled with the joint name, and
// each End Site one labelled "<parent>_end". BVH states no units: the CMU conversions use the CMU
// ASF units (1/0.45 inch), so positions are scaled by 0.0254/0.45 m; Y-up.
#include <string>
#include <string_view>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Reads BVH motion files: forward kinematics of the hierarchy; each joint's position becomes a marker.
class BvhReader {
 public:
  /// Metres per BVH unit (CMU BVH: ASF units of 1/0.45 inch).
  static constexpr double kMetresPerUnit = 0.0254 / 0.45;

  /// Throws ReadError("FILE: reason").
  static Recording read(const std::string& path);
  /// Parses BVH text already in memory; `name` is used as Recording::file and in errors.
  static Recording parse(std::string_view text, const std::string& name);
};

}  // namespace aspace::acquisition
