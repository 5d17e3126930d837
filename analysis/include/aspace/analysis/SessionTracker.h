#pragma once
// SessionTracker: the online pipeline of one session, frame by frame: marker frame -> joints
// (marker set bound to the session's labels) -> posture (causal PostureExtractor) -> aSpace
// coordinates y = E_mᵀ(x − x̄) -> PhaseTracker -> events, plus per-limb deviation from the
// reference at the tracked phase, summarised at each stride completion.
//
// No sockets here: the online stage feeds it from the wire, `aspace evaluate` from a file, with the
// same code. Causal (uses frames up to the current one), constant work per frame, and after the
// first frame with a usable posture (which fixes the up axis) it allocates nothing per frame.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/OnlineStrikeDetector.h"
#include "aspace/analysis/PhaseTracker.h"
#include "aspace/analysis/PostureExtractor.h"
#include "aspace/analysis/StrideDeviation.h"
#include "aspace/analysis/UpAxisDetector.h"
#include "aspace/analysis/OnlineModel.h"

namespace aspace::analysis {

/// A foot event the session detected causally: a strike or a foot off of one foot (docs/online.md,
/// "Foot events"). Published on the wire as a FootEvent message.
struct FootEvent {
  enum class Kind : std::uint8_t { Strike, FootOff };
  Kind kind = Kind::Strike;
  bool right = true;
  double time_s = 0;  ///< when it happened (up to a frame or two before the frame that reported it)
};

class SessionTracker {
 public:
  /// Binds `marker_set` (or, when null, the best preset) to `labels`. When they cannot give the
  /// model's full-body posture but give the lower body and the model carries its lower-body twin
  /// (OnlineModel::lower_body), that one is tracked (model() says which). The up axis is found by UpAxisRule from the
  /// first frame where a top joint and a foot are visible; `declared_up_axis` ('x', 'y', 'z', or 0
  /// when the source does not say) is used until then, and reported when the data contradict it
  /// (upAxisConflict()), so a wrong declaration never bends the postures. Throws
  /// std::invalid_argument naming what is missing when the labels cannot give the model's posture.
  SessionTracker(std::shared_ptr<const OnlineModel> model, const std::vector<std::string>& labels,
                 char declared_up_axis, double rate_hz, const MarkerSet* marker_set = nullptr);
  /// The same with the labels already bound (bindLabels() of them): a stage that sees many sessions
  /// with one rig's labels binds them once (ranking the presets is most of a session's set-up).
  SessionTracker(std::shared_ptr<const OnlineModel> model, const MarkerSetChoice& choice, std::size_t label_count,
                 char declared_up_axis, double rate_hz);
  /// `marker_set` bound to `labels`, or the best preset when it is null.
  static MarkerSetChoice bindLabels(const std::vector<std::string>& labels, const MarkerSet* marker_set);

  /// One frame: `xyz` holds markerCount() * 3 values in metres (NaN = missing), or nullptr when
  /// the frame never arrived. Times must increase; gaps are bridged by the tracker.
  const PhaseEstimate& process(const double* xyz, double time_s);
  /// Events of the last process() call.
  std::span<const PhaseTrackerEvent> events() const { return tracker_.events(); }
  /// Foot events detected by the last process() call.
  std::span<const FootEvent> footEvents() const { return {foot_events_.data(), static_cast<std::size_t>(foot_event_count_)}; }
  const PhaseEstimate& estimate() const { return tracker_.estimate(); }
  /// aSpace coordinates of the last frame (valid when postureValid()).
  const Eigen::VectorXd& aspace() const { return y_; }
  bool postureValid() const { return posture_valid_; }

  /// True when the last process() completed a stride while tracking: limbDeviation() then holds
  /// the RMS deviation (radians, over the limb's three angles) of each limb over that stride.
  bool strideSummaryReady() const { return summary_ready_; }
  const Eigen::VectorXd& limbDeviation() const { return limb_deviation_; }
  std::int64_t summaryStride() const { return summary_stride_; }

  /// Heel peaks and troughs fused into the tracker since construction (0 when the model has none).
  std::uint64_t heelObservations() const { return heel_observations_; }
  /// The session bias in use: cycles added to the tracker's phase (0 when off or before the first
  /// heel peak while locked; OnlineModel::session_bias_gain), and the heel peaks it rests on.
  double sessionBias() const { return tracker_.phaseOffset(); }
  int sessionBiasPeaks() const { return bias_count_; }
  const OnlineModel& model() const { return *model_; }
  const std::string& markerSetName() const { return marker_set_; }
  int markerCount() const { return marker_count_; }
  /// Up axis in use (nullopt until found or declared).
  const std::optional<UpAxis>& upAxis() const { return up_axis_; }
  enum class UpAxisSource { None, Declared, Detected };
  UpAxisSource upAxisSource() const { return up_axis_source_; }
  /// True when the source declared an axis that the detected one contradicts.
  bool upAxisConflict() const { return up_axis_conflict_; }
  void reset();

 private:
  void findUpAxis(const double* xyz);
  void useUpAxis(const UpAxis& up, UpAxisSource source);

  std::shared_ptr<const OnlineModel> model_;
  MarkerSetBinding binding_;
  std::string marker_set_;
  int marker_count_ = 0;
  std::optional<UpAxis> declared_up_axis_;
  UpAxisSource up_axis_source_ = UpAxisSource::None;
  bool up_axis_conflict_ = false;
  double rate_hz_ = 30.0;
  std::optional<UpAxis> up_axis_;
  std::optional<PostureExtractor> extractor_;
  PhaseTracker tracker_;
  void queueFootEvent(FootEvent::Kind kind, bool right, double time_s);
  void addBiasResidual(double peak_phase, double peak_time);

  // Heel peaks and troughs (right, left) observed causally: phase observations and foot events.
  std::array<OnlineStrikeDetector, 2> heel_peaks_{}, heel_troughs_{};
  bool heel_landmark_[2] = {false, false};  // heel (true) or ankle for each side
  std::array<PhaseObservation, 4> observations_{};
  std::uint64_t heel_observations_ = 0;
  // Session bias: sum and count of the residuals (tracked phase at a heel peak minus the model's
  // phase of that peak, cycles) seen while locked.
  double bias_sum_ = 0;
  int bias_count_ = 0;
  // Foot events of the last frame, and those found before their time (a delay puts them after the
  // frame that found them): one pending per foot and kind.
  std::array<FootEvent, 8> foot_events_{};
  int foot_event_count_ = 0;
  std::array<FootEvent, 4> pending_{};
  std::array<bool, 4> has_pending_{};
  StrideDeviation deviation_;
  JointFrame joints_{};
  Eigen::VectorXd posture_, centred_, y_, rms_, limb_deviation_;
  bool posture_valid_ = false;
  bool summary_ready_ = false;
  std::int64_t summary_stride_ = 0;
};

}  // namespace aspace::analysis
