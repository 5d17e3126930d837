#pragma once
// BvhHierarchy — the HIERARCHY part of a BVH file (ROOT/JOINT/End Site, OFFSET, CHANNELS in any
// order) and its forward kinematics: a joint's global transform is parent * T(OFFSET) * the
// channel transforms in listed order (so "Zrotation Yrotation Xrotation" is Rz * Ry * Rx).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace aspace::acquisition {

class TextLines;

class BvhHierarchy {
 public:
  enum class Channel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

  struct Joint {
    std::string name;  ///< End Sites are named "<parent>_end"
    int parent = -1;   ///< index into joints(); -1 for the ROOT
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<Channel> channels;
    int first_value = 0;  ///< index of its first channel in a frame's values
    bool end_site = false;
  };

  /// Parses from line `first` (the HIERARCHY line) up to the MOTION line; returns the index of
  /// the MOTION line. Throws ReadError naming the line.
  std::size_t parse(const TextLines& lines, std::size_t first);

  /// Joints in file order: a parent precedes its children.
  const std::vector<Joint>& joints() const { return joints_; }
  /// Values per frame (sum of the channel counts).
  int channelCount() const { return channel_count_; }

  /// Global joint positions (file units) for one frame of channelCount() values (degrees).
  /// `positions` and `rotations` must have joints().size() entries; nothing is allocated.
  void pose(const double* values, std::vector<Eigen::Vector3d>& positions,
            std::vector<Eigen::Matrix3d>& rotations) const;

 private:
  std::vector<Joint> joints_;
  int channel_count_ = 0;
};

}  // namespace aspace::acquisition
