#pragma once
// aspace::analysis — foot off from coordinates (Zeni, Richards & Higginson 2008): a foot leaves the
// ground when its toe is farthest behind the pelvis along the walking direction. The walking
// direction is the pelvis' own horizontal travel around each frame, so curved paths are followed.
#include <Eigen/Core>
#include <vector>

namespace aspace::analysis {

class FootOffDetector {
 public:
  struct Options {
    double min_interval_s = 0.6;    ///< foot offs of one foot are at least this far apart
    double min_prominence_m = 0.1;  ///< the toe travels at least this far forwards between two foot offs
    double heading_window_s = 0.5;  ///< pelvis travel over this window gives the walking direction
  };

  FootOffDetector() = default;
  explicit FootOffDetector(Options o) : options_(o) {}

  /// `toe`, `pelvis`: frames x 3 positions (metres, NaN where missing) at `rate_hz`, row 0 at time
  /// `t0`; `up`: the laboratory vertical. Times of the foot offs, refined to sub-frame by a parabola.
  std::vector<double> detect(const Eigen::MatrixX3d& toe, const Eigen::MatrixX3d& pelvis, const Eigen::Vector3d& up,
                             double rate_hz, double t0) const;

 private:
  Options options_{};
};

}  // namespace aspace::analysis
