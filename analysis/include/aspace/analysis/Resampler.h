#pragma once
// aspace::analysis — resamples marker trajectories to a target rate (30 Hz, the live rate) by
// cubic Hermite (Catmull-Rom) interpolation over valid samples. A gap is bridged only when it is
// shorter than maxGapSeconds(); longer gaps stay missing, never invented.
#include "aspace/analysis/MarkerSequence.h"

namespace aspace::analysis {

class Resampler {
 public:
  explicit Resampler(double target_hz = 30.0, double max_gap_s = 0.1)
      : target_hz_(target_hz), max_gap_s_(max_gap_s) {}

  double targetRate() const { return target_hz_; }
  /// Longest run of missing source time (between two valid samples) that is interpolated over.
  double maxGapSeconds() const { return max_gap_s_; }

  /// Output row k lies at time k / target_hz after input row 0; rows cover the input's time span.
  /// A source or target rate outside [1 Hz, 100 kHz] (or NaN) gives an empty sequence with the
  /// input labels.
  MarkerSequence resample(const MarkerSequence& input) const;

  /// Number of output rows for `frames` input rows at `source_hz` (0 when a rate is outside
  /// [1 Hz, 100 kHz] or the count would not fit an int).
  int outputFrames(int frames, double source_hz) const;

 private:
  double target_hz_;
  double max_gap_s_;
};

}  // namespace aspace::analysis
