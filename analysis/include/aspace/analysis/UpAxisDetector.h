#pragma once
// aspace::analysis — finds a recording's vertical axis (gravity) from where the head sits relative
// to the feet, and gives the rotation to the internal frame.
//
// Internal frame (used by every posture computation): right-handed, metres, +Y up; after heading
// normalisation +Z is the walking direction and +X the walker's left (docs/method.md §3, Eq. 2, takes y
// vertical, so angles are computed directly in this frame).
#include <Eigen/Core>
#include <optional>

#include "aspace/analysis/MarkerSequence.h"
#include "aspace/analysis/MarkerSetBinding.h"

namespace aspace::analysis {

/// A signed lab axis: axis 0/1/2 = x/y/z, sign +1 or -1.
struct UpAxis {
  int axis = 1;
  int sign = 1;
  char letter() const { return "xyz"[axis]; }
  /// Rotation taking lab coordinates to the internal Y-up frame (proper rotation, det +1).
  Eigen::Matrix3d toInternal() const;
  /// The axis a file declares ('x', 'y', 'z', either case; positive), or nullopt for anything else.
  static std::optional<UpAxis> declared(char letter);
  bool operator==(const UpAxis&) const = default;
};

/// The one up-axis rule, used offline over a trial and online on single frames: the vector from
/// the feet (mean of the valid ankles and heels) up to the first valid of head, thorax, left and
/// right shoulder, pelvis; its dominant component, with its sign, is up when it exceeds 10 cm (a
/// standing body; anything shorter is not evidence).
struct UpAxisRule {
  static constexpr double kMinHeightM = 0.1;
  /// Head-above-feet vector of one frame's joints (nullopt when no top or no foot is valid).
  static std::optional<Eigen::Vector3d> headAboveFeet(const JointFrame& joints);
  /// The up axis a head-above-feet vector shows, or nullopt when it is too short.
  static std::optional<UpAxis> fromVector(const Eigen::Vector3d& head_above_feet);
};

class UpAxisDetector {
 public:
  enum class Status { Success, NoData };

  /// UpAxisRule on the mean head-above-feet vector over the frames where it exists, using the
  /// first top joint (head, thorax, shoulders, pelvis) the binding resolves and that gives a result.
  UpAxisDetector& compute(const MarkerSequence& markers, const MarkerSetBinding& binding);
  Status info() const { return status_; }
  UpAxis upAxis() const { return up_; }
  /// |dominant component| / norm of the mean head-to-feet vector (1 = perfectly vertical).
  double confidence() const { return confidence_; }
  int framesUsed() const { return frames_used_; }

 private:
  Status status_ = Status::NoData;
  UpAxis up_{};
  double confidence_ = 0.0;
  int frames_used_ = 0;
};

}  // namespace aspace::analysis
