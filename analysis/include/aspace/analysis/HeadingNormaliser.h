#pragma once
// aspace::analysis — heading normalisation (docs/method.md §2, deviation from the paper): moves the
// pelvis centre to the origin horizontally and turns the body about the vertical (+Y) axis so the
// walking direction points along +Z. The walking direction is the smoothed horizontal pelvis
// velocity; when the walker (nearly) stands still it is the pelvis' forward normal,
// up x (right hip - left hip).
//
// Offline: headings() smooths the velocity with a centred window. Online: update() keeps an
// exponentially smoothed velocity (causal, constant work, no allocation).
#include <vector>

#include "aspace/analysis/Joint.h"

namespace aspace::analysis {

class HeadingNormaliser {
 public:
  struct Options {
    double window_s = 0.5;          ///< offline: half-width of the centred velocity window
    double time_constant_s = 1.0;   ///< online: time constant of the velocity smoothing
    double min_speed_mps = 0.15;    ///< below this, use the hips' forward normal
  };

  HeadingNormaliser() = default;
  explicit HeadingNormaliser(Options o) : options_(o) {}
  const Options& options() const { return options_; }

  /// Yaw of each frame (radians, atan2(forward.x, forward.z)), NaN when neither the velocity nor
  /// the hips give a direction. Joints in the internal Y-up frame.
  std::vector<double> headings(const std::vector<JointFrame>& joints, double rate_hz) const;

  /// Causal heading for the next frame (dt_s since the previous one); NaN when unknown.
  double update(const JointFrame& joints, double dt_s);
  void reset();

  /// Translates the pelvis to the horizontal origin and rotates by -yaw about +Y, in place.
  /// Invalid columns stay NaN.
  static void apply(JointFrame& joints, double yaw);
  /// Forward normal from the hips, as a yaw; NaN when a hip is missing or the hips are vertical.
  static double hipsYaw(const JointFrame& joints);

 private:
  Options options_{};
  double vx_ = 0.0, vz_ = 0.0;     // smoothed horizontal pelvis velocity
  double px_ = 0.0, pz_ = 0.0;     // previous pelvis position
  bool have_previous_ = false;
  double last_yaw_ = 0.0;
  bool have_yaw_ = false;
};

}  // namespace aspace::analysis
