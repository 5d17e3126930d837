#pragma once
// aspace::analysis — what the online tracker needs from a trained ActionModel: the reference
// cycle (mean manifold resampled to uniform gait phase, in aSpace coordinates), the weights of the
// whitened distance (1/λ_k of the aSpace), the key-frames in cycle order, and the reference
// postures (the back-projected cycle, for per-limb deviation). Also holds the tracker settings
// calibrated by leaving one walker out (docs/method.md §9; docs/online.md gives the measurement).
#include <Eigen/Core>

#include "aspace/analysis/ActionModel.h"
#include "aspace/analysis/PhaseReference.h"
#include "aspace/analysis/PhaseTracker.h"

namespace aspace::analysis {

/// Tracker settings calibrated on walkers left out of training (never on training strides).
struct TrackerCalibration {
  double likelihood_scale = 0.2;   ///< multiplies the whitened distance in the likelihood
  double min_stride_hz = 0.6;      ///< speed prior: slowest stride frequency
  double max_stride_hz = 1.3;      ///< fastest
  int phase_bins = 100;            ///< reference samples per cycle
  int frequency_bins = 11;         ///< stride-frequency rows of the tracker's belief
  /// Heel-peak observations (StrikePhaseEstimator): SD in cycles of the phase a detected heel peak
  /// stands for; 0 turns them off (aSpace posture alone).
  double heel_peak_sd = 0.015;
  /// Heel-trough observations (farthest behind the pelvis, near each foot off), SD in cycles; 0 = off.
  double heel_trough_sd = 0.010;
  /// Added to the model's phase (cycles): moves the model's p = 0 (its training strides' strikes,
  /// annotated or detected) onto the annotated strike. Calibrated on the tuning walkers of
  /// data/splits.json (docs/accuracy.md).
  double phase_offset = 0.012;
  /// Foot events (SessionTracker::footEvents): a strike at the heel peak + strike_delay_s, a foot off
  /// at the heel trough + foot_off_delay_s; calibrated on the tuning walkers' annotated events.
  double strike_delay_s = 0.027;
  double foot_off_delay_s = 0.040;
  /// When > 0, the strike's delay after the heel peak scales with the stride (cadence) instead: this
  /// many cycles at the tracker's current stride frequency, in place of strike_delay_s. Calibrated
  /// like strike_delay_s, on the tuning walkers' annotated strikes (docs/accuracy.md, "Foot events").
  double strike_delay_cycles = 0.029;
  /// Session bias (online per-walker lag removal, SessionTracker::sessionBias): each heel peak seen
  /// while locked gives the tracked phase there minus the phase the model puts the peak at; their
  /// mean, shrunk toward 0 by `session_bias_prior` zero residuals, moves the published phase by
  /// −session_bias_gain × it (gain 1: the tracked phase follows the session's own heel peaks).
  /// Gain 0 turns it off. Chosen on the tuning walkers (docs/accuracy.md, "Session bias").
  double session_bias_gain = 0;
  double session_bias_prior = 4;
  /// The tracker configuration these values give at `frame_rate_hz`.
  PhaseTrackerConfig trackerConfig(double frame_rate_hz = 30.0) const;
};

class PhaseReferenceBuilder {
 public:
  /// `bins` samples of the model's mean manifold at phase i / bins (cyclic linear interpolation of
  /// its S rows), weights 1/λ_k, key-frames sorted by phase p. `phase_offset` (cycles) moves the
  /// tracked phase against the model's: bin i holds the model's phase i / bins − offset, key-frames
  /// sit at p + offset (TrackerCalibration::phase_offset). Throws std::invalid_argument when the
  /// model has no mean manifold or no key-frames.
  static PhaseReference build(const ActionModel& model, int bins, double phase_offset = 0.0);
  /// bins x n reference postures: x̄ + E_m r(i / bins).
  static Eigen::MatrixXd referencePostures(const ActionModel& model, const PhaseReference& reference);
};

}  // namespace aspace::analysis
