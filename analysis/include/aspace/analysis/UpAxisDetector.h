#pragma once
// aspace::analysis — finds a recording's vertical axis (gravity) from where the head sits relative
// to the feet, and gives the rotation to the internal frame.
//
// Internal frame (used by every posture computation): right-handed, metres, +Y up; after heading
// normalisation +Z is the walking direction and +X the walker's left (METHOD.md Eq. 2 takes y
// vertical, so angles are computed directly in this frame).
#include <Eigen/Core>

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
};

class UpAxisDetector {
 public:
  enum class Status { Success, NoData };

  /// Mean of (head or thorax or shoulders) minus (ankles or heels) over frames where both exist;
  /// the dominant component is the up axis. Falls back to pelvis minus ankles.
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
