#pragma once
// aspace::analysis — one gait cycle of postures, the unit the aSpace model is trained on.
// Rows are frames at 30 Hz from a right foot strike to the next right foot strike, BOTH ends
// included: row 0 is at normalised time p = 0 and the last row at p = 1.
#include <Eigen/Core>
#include <limits>
#include <string>

namespace aspace::analysis {

struct Stride {
  Eigen::MatrixXd postures;                 ///< frames x n posture values
  Eigen::Array<bool, Eigen::Dynamic, 1> valid;  ///< per frame; false = skip when fitting (may be empty = all valid)
  std::string source;                       ///< file the stride came from (provenance)
  /// Phase in [0, 1) of each foot's causal heel peak inside the stride (StrikePhaseEstimator); NaN
  /// when not measured (no heel/ankle, or no peak).
  double right_heel_peak = std::numeric_limits<double>::quiet_NaN();
  double left_heel_peak = std::numeric_limits<double>::quiet_NaN();
  /// The same for each heel's trough (farthest behind the pelvis, near its foot off).
  double right_heel_trough = std::numeric_limits<double>::quiet_NaN();
  double left_heel_trough = std::numeric_limits<double>::quiet_NaN();

  int frameCount() const { return static_cast<int>(postures.rows()); }
  bool isValid(int frame) const { return valid.size() == 0 || valid(frame); }
  int validCount() const {
    return valid.size() == 0 ? frameCount() : static_cast<int>(valid.count());
  }
};

}  // namespace aspace::analysis
