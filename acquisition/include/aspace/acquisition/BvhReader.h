#pragma once
#include <string>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Reads BVH motion files: forward kinematics of the hierarchy; each joint's position becomes a marker.
class BvhReader {
 public:
  /// Throws ReadError("FILE: reason").
  static Recording read(const std::string& path);
};

}  // namespace aspace::acquisition
