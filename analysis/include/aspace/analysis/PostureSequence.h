#pragma once
// aspace::analysis — posture vectors of a recording (one row per frame), with per-frame validity
// and the heading-normalised joints they came from.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "aspace/analysis/BodyModel.h"
#include "aspace/analysis/Joint.h"

namespace aspace::analysis {

struct PostureSequence {
  using Values = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  PostureVariant variant = PostureVariant::FullBody;
  double rate_hz = 0.0;
  double leg_length_m = 0.0;       ///< mean thigh + leg length used to normalise u
  Values values;                   ///< frames x postureSize(variant); NaN rows where invalid
  std::vector<std::uint8_t> valid; ///< 1 = the row is a posture
  std::vector<JointFrame> joints;  ///< heading-normalised joints (internal frame)
  std::vector<double> yaw;         ///< heading removed from each frame (radians, NaN unknown)

  int frameCount() const { return static_cast<int>(values.rows()); }
  int validCount() const;
};

}  // namespace aspace::analysis
