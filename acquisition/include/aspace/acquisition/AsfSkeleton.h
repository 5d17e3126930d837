#pragma once
// AsfSkeleton — an Acclaim Skeleton File (ASF v1.10; CMU and Vicon/Blade dialects) as data:
// units, root (transformation order, axis, position, orientation) and bones (direction, length,
// axis C with its Euler order, degrees of freedom), ordered so that a parent always precedes its
// children. Directions and axes are in the global frame of the rest pose, as the ASF defines them.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace aspace::acquisition {

class AsfSkeleton {
 public:
  /// One degree of freedom of the root or a bone, as named in the ASF (rx ... tz, l).
  enum class Dof { RX, RY, RZ, TX, TY, TZ, L };

  struct Bone {
    std::string name;
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit vector, global rest frame
    double length = 0.0;                                  ///< skeleton length units
    Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();   ///< C: bone local frame in global frame
    std::vector<Dof> dofs;                                ///< AMC values come in this order
    int parent = -1;                                      ///< index into bones; -1 = the root
  };

  struct Root {
    std::vector<Dof> order;  ///< AMC root values come in this order (CMU: TX TY TZ RX RY RZ)
    Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();  ///< from `orientation` with `axis` order
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
  };

  static AsfSkeleton read(const std::string& path);
  /// Throws ReadError("NAME: line N: reason").
  static AsfSkeleton parse(std::string_view text, const std::string& name);

  const std::string& file() const { return file_; }
  const Root& root() const { return root_; }
  /// Bones in evaluation order: parents before children.
  const std::vector<Bone>& bones() const { return bones_; }
  /// Index of the bone with this name in bones(), or -1.
  int indexOf(std::string_view name) const;
  /// The `:units length` multiplier (CMU: 0.45).
  double lengthMultiplier() const { return length_multiplier_; }
  /// Metres per skeleton length unit: the ASF length multiplier applies to inches
  /// (CMU: length 0.45, so one unit is 0.0254 / 0.45 m = 0.05644 m).
  double metresPerUnit() const { return 0.0254 / length_multiplier_; }
  /// Whether `:units angle` is deg (the AMC may override with :DEGREES/:RADIANS).
  bool anglesInDegrees() const { return degrees_; }

 private:
  std::string file_;
  Root root_;
  std::vector<Bone> bones_;
  double length_multiplier_ = 1.0;
  bool degrees_ = true;
};

}  // namespace aspace::acquisition
