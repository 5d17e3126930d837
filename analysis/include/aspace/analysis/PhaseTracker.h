#pragma once
// Online gait-phase tracking against a trained reference cycle (docs/method.md §9).
//
// Inputs per frame: aSpace coordinates y (or "no usable posture"), the frame's capture time, and
// any direct phase observations (heel peaks, StrikePhaseEstimator) seen since the last frame.
// Outputs per frame: a PhaseEstimate (phase in [0,1), stride frequency, confidence, whitened distance,
// status) and the events the frame produced (key-frame passed, stride completed, tracking acquired /
// lost), each with a time interpolated between frames.
//
// Method: a discretised belief over (gait phase × stride frequency): a forward-moving transition
// (each frequency row shifts by f·dt of a cycle, with a little phase diffusion and frequency drift)
// and a likelihood exp(−½·scale·d) from the whitened distance d to the reference at each phase;
// an observation multiplies in a Gaussian (plus uniform tail) around its phase carried forward along
// each frequency row. It is causal (uses frames up to the current one), costs the same for every frame
// (plus a bounded window per observation) and allocates nothing after construction. The read-only
// part (PhaseTrackerTables) can be shared by many trackers. Frame gaps are bridged by prediction
// alone ("coasting"); gaps longer than max_coast_s reset the belief so the tracker re-acquires.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <span>

#include "aspace/analysis/PhaseReference.h"
#include "aspace/analysis/PhaseTrackerConfig.h"
#include "aspace/analysis/PhaseTrackerTables.h"

namespace aspace::analysis {


/// A direct observation of the gait phase at an instant up to a few frames back: for example a
/// detected heel strike, at the phase where the training strides put that event. The tracker
/// carries it forward to the current frame along each stride-frequency row, so an observation
/// corrects the frequency as well as the phase.
struct PhaseObservation {
  double phase = 0;   ///< [0, 1)
  double time_s = 0;  ///< when the event happened (may be before the current frame)
  double sd = 0.02;   ///< standard deviation in cycles
};

/// Named as on the wire and in every tool's output (proto::TrackingStatus: acquiring, locked, coasting, lost).
enum class TrackingStatus : std::uint8_t { Acquiring = 0, Locked = 1, Coasting = 2, Lost = 3 };

struct PhaseEstimate {
  double time_s = 0;
  double phase = 0;          ///< gait phase in [0, 1), 0 = right foot strike
  double arc = 0;            ///< arc-length position on the p-action in [0, 1)
  double stride_hz = 0;      ///< estimated stride frequency (cycles per second)
  double confidence = 0;     ///< concentration of the phase belief in [0, 1]
  double distance = -1;      ///< whitened distance of y to the reference at the estimated phase; -1 = no posture
  TrackingStatus status = TrackingStatus::Acquiring;
  std::int64_t stride_index = 0;  ///< strides completed since tracking began
  int frames_coasted = 0;         ///< frames bridged by prediction in this update
};

struct PhaseTrackerEvent {
  enum class Kind : std::uint8_t { KeyFrame, StrideCompleted, TrackingAcquired, TrackingLost };
  Kind kind = Kind::KeyFrame;
  double time_s = 0;             ///< interpolated between frames where it is a crossing
  int keyframe = -1;             ///< for KeyFrame
  std::int64_t stride_index = 0;  ///< stride the event belongs to (completed stride for StrideCompleted)
  /// For StrideCompleted: time since the previous completion while locked; 0 for the first crossing
  /// since tracking was (re)acquired, which ends a stride whose start was not seen.
  double stride_duration_s = 0;
};

class PhaseTracker {
 public:
  static constexpr int kMaxEventsPerUpdate = 32;

  PhaseTracker(const PhaseReference& reference, const PhaseTrackerConfig& config = {});
  /// A tracker on shared tables (one per model; see PhaseTrackerTables).
  explicit PhaseTracker(std::shared_ptr<const PhaseTrackerTables> tables);

  /// Forgets everything: uniform belief, status Acquiring, stride count 0.
  void reset();
  /// One frame. `y` holds reference.dimensions() values, or is nullptr when the frame has no usable
  /// posture (the belief is then predicted only). `observations` (may be empty) are fused after the
  /// posture. Times must not decrease; a repeated or earlier time is ignored (returns the previous
  /// estimate).
  const PhaseEstimate& update(const double* y, double time_s, std::span<const PhaseObservation> observations = {});
  /// Events produced by the last update.
  std::span<const PhaseTrackerEvent> events() const { return {events_.data(), static_cast<size_t>(event_count_)}; }
  const PhaseEstimate& estimate() const { return estimate_; }
  const PhaseReference& reference() const { return tables_->reference(); }
  const PhaseTrackerConfig& config() const { return tables_->config(); }
  const std::shared_ptr<const PhaseTrackerTables>& tables() const { return tables_; }
  /// Marginal belief over phase bins (for displays and tests).
  const Eigen::VectorXd& phaseMarginal() const { return phase_marginal_; }
  /// Cycles added to the belief's phase in the estimate and its events from the next update on (a
  /// per-session correction, SessionTracker's session bias); the belief itself is not moved. 0 at
  /// construction and after reset(); kept when a long gap restarts the belief.
  void setPhaseOffset(double cycles) { output_offset_ = cycles; }
  double phaseOffset() const { return output_offset_; }

 private:
  // Prediction over `steps` frames, the posture's likelihood and the observations, then summarise.
  void advance(int steps, const double* y, std::span<const PhaseObservation> observations, double time_s);
  bool likelihood(const double* y, float* weight, double* scratch);  // false: the posture carries no information
  void applyObservation(const PhaseObservation& o, double time_s, double* window);
  void summarise(double alpha, double gamma, const float* colsum, const float* rowsum);
  void emitCrossings(double previous_time, double time);
  void push(const PhaseTrackerEvent& e);

  std::shared_ptr<const PhaseTrackerTables> tables_;
  int phase_bins_;
  // Single precision: half the memory a cold belief brings in per frame (thousands of sessions in
  // turn); its values stay within [1e-28, 1] (PhaseTracker.cpp), far from float's limits.
  using Belief = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Belief belief_;                     // frequency rows x phase_bins: the belief is scale·belief_ + offset
  double belief_scale_ = 1;
  double belief_offset_ = 0;
  // Update scratch (shifted belief, likelihood, column and row sums, a window of doubles) lives in
  // a per-thread workspace shared by all trackers (PhaseTracker.cpp says why).
  Eigen::VectorXd distance_;          // per phase bin
  Eigen::VectorXd phase_marginal_;
  PhaseEstimate estimate_;
  bool started_ = false;
  double output_offset_ = 0;  // cycles added to the belief's phase in estimate_
  double last_time_ = 0;
  double monotone_progress_ = 0;  // unwrapped phase that never decreases (cycles)
  double last_completion_time_ = -1;
  std::array<PhaseTrackerEvent, kMaxEventsPerUpdate> events_{};
  int event_count_ = 0;
};

}  // namespace aspace::analysis
