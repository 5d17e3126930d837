#pragma once
// aspace::analysis — settings of the online phase tracker (PhaseTracker); the calibrated values
// come from TrackerCalibration (PhaseReferenceBuilder.h).

namespace aspace::analysis {

struct PhaseTrackerConfig {
  double frame_rate_hz = 30.0;
  int frequency_bins = 25;
  double min_stride_hz = 0.4;   ///< slowest stride frequency considered (2.5 s strides)
  double max_stride_hz = 1.6;   ///< fastest (0.625 s strides)
  double phase_diffusion = 0.04;  ///< share of belief moving one phase bin either way per frame
  double frequency_drift = 0.02;  ///< share of belief moving one frequency bin either way per frame
  double likelihood_scale = 1.0;  ///< multiplies d in exp(−½·scale·d); < 1 widens the likelihood
  double belief_floor = 1e-4;     ///< share of belief spread uniformly each frame, so a wrong lock can recover
  double acquire_confidence = 0.9;   ///< confidence needed to report Tracking
  double lost_confidence = 0.6;      ///< below this while Tracking: Lost
  double max_coast_s = 0.5;          ///< longer gaps reset the belief
  /// Probability that an observation is false (so one false detection cannot erase a
  /// well-supported belief): likelihood = tail·uniform + (1 − tail)·Gaussian density.
  double observation_tail = 0.05;
};

}  // namespace aspace::analysis
