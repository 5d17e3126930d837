#pragma once
// aspace::analysis — marker frames -> posture vectors (docs/method.md §2-3): joints from the bound
// marker set, rotation to the internal Y-up frame, heading normalisation, Eq. 2 angles relative
// to the parent limb, and u = pelvis height / leg length.
//
// Two paths: extractAll() for a whole recording (offline: centred heading window, leg length =
// mean thigh + leg over the trial) and extract() for one frame at a time (online: causal heading,
// leg length from the options or a running mean; constant work, no allocation per frame).
#include <Eigen/Core>

#include "aspace/analysis/BodyModel.h"
#include "aspace/analysis/HeadingNormaliser.h"
#include "aspace/analysis/MarkerSequence.h"
#include "aspace/analysis/MarkerSetBinding.h"
#include "aspace/analysis/PostureSequence.h"

namespace aspace::analysis {

class PostureExtractor {
 public:
  struct Options {
    PostureVariant variant = PostureVariant::FullBody;
    Eigen::Matrix3d to_internal = Eigen::Matrix3d::Identity();  ///< lab -> Y-up (UpAxis::toInternal)
    double leg_length_m = 0.0;  ///< > 0: fixed (e.g. from the model); 0: estimated from the data
    HeadingNormaliser::Options heading{};
  };

  PostureExtractor(MarkerSetBinding binding, Options options, double rate_hz);

  int postureSize() const { return BodyModel::postureSize(options_.variant); }
  const Options& options() const { return options_; }
  const MarkerSetBinding& binding() const { return binding_; }

  /// Online: one frame (markerCount()*3 values, NaN missing) -> `posture` (postureSize() values).
  /// Returns false and writes NaN when the frame has no valid posture.
  bool extract(const double* frame_xyz, double* posture);
  /// Heading-normalised joints of the last extract() call.
  const JointFrame& lastJoints() const { return joints_; }
  /// Leg length in use online (fixed or running mean; 0 before the first estimate).
  double legLength() const;
  void reset();

  /// Offline: every frame of a recording (must have binding().markerCount() markers).
  PostureSequence extractAll(const MarkerSequence& markers) const;

  /// Mean (thigh + leg) length of the sides present in one frame, or NaN.
  static double legLengthOf(const JointFrame& internal_joints);

 private:
  void toInternal(JointFrame& j) const;

  MarkerSetBinding binding_;
  Options options_;
  double rate_hz_;
  HeadingNormaliser heading_;
  JointFrame joints_{};
  double leg_sum_ = 0.0;
  long leg_count_ = 0;
};

}  // namespace aspace::analysis
