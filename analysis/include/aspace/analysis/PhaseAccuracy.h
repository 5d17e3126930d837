#pragma once
// Scores a phase track against a truth of right foot strikes (what `aspace evaluate` reports;
// docs/accuracy.md gives the protocol). Truth phase rises linearly from 0 to 1 between consecutive
// truth strikes; before the first strike it is extrapolated with the first stride's duration and
// after the last with the last one's (at most one stride either way). Every frame from the tracker's
// first lock is scored; acquisition is reported as a time of its own. A truth stride longer than
// 1.6 × the median (a strike the truth missed) is left unscored, and so are the events inside it.
#include <string>
#include <utility>
#include <vector>

namespace aspace::analysis {

struct PhaseAccuracyInput {
  std::vector<double> frame_time_s;  ///< time of every tracked frame, increasing
  std::vector<double> frame_phase;   ///< the tracker's phase at that frame (its best guess, even while acquiring)
  std::vector<double> truth_strikes_s;      ///< right foot strikes of the truth, increasing
  std::vector<double> completion_times_s;   ///< stride-completed events
  std::vector<int> keyframe_sequence;       ///< key-frame indices in the order the events came
  int keyframe_count = 0;
  double first_frame_s = 0;
  double acquired_s = -1;  ///< time of the first tracking-acquired event, -1 if never
};

/// Events of one kind matched one to one against their truth (nearest first, within a window).
struct EventMatch {
  std::vector<double> errors_s;  ///< detected − truth, per matched truth event, in truth order
  int truth = 0;                 ///< truth events considered
  int missed = 0;                ///< truth events with no detection within the window
  int extra = 0;                 ///< detections inside the truth's span matched to none
  /// Pairs each truth event in [from_s, to_s] with the nearest unused detection within `window_s`.
  /// Detections count as extra only between the first truth event − window and the last + window;
  /// `ignore` (pairs of [begin, end]) are spans where neither side counts.
  static EventMatch match(const std::vector<double>& truth, const std::vector<double>& detected, double window_s,
                          double from_s, double to_s, const std::vector<std::pair<double, double>>& ignore = {});
};

struct PhaseAccuracyResult {
  double phase_rmse_pct = -1;         ///< over the scored frames; -1: none
  double stride_start_error_ms = -1;  ///< median |completion − strike|; -1: no strike matched
  double stride_start_p95_ms = -1;    ///< 95th percentile of |completion − strike|
  double stride_start_bias_ms = 0;    ///< median of completion − strike (negative: early)
  std::vector<double> stride_start_errors_ms;  ///< signed, per matched strike
  std::vector<double> stride_phase_rmse_pct;   ///< per complete truth stride with scored frames
  int missed_strides = 0;   ///< truth strikes after the first lock with no completion within the window
  int extra_strides = 0;    ///< completions matching no truth strike
  int annotated_strikes = 0;  ///< truth strikes after the first lock (those that can be missed)
  int truth_strides = 0;      ///< complete, plausible truth strides (consecutive strikes) in the trial
  int frames_scored = 0;
  double acquire_s = -1;              ///< acquired − first frame; -1 if never acquired
  int keyframe_order_errors = 0;      ///< key-frame events that are not the successor of the previous one
  std::string unscored_reason;        ///< why no phase error could be scored ("" when scored)
};

class PhaseAccuracy {
 public:
  static PhaseAccuracyResult compute(const PhaseAccuracyInput& in, double miss_window_s = 0.2);
  /// Truth phase at t (NaN outside the scored span or inside an implausible truth stride).
  static double truthPhase(const std::vector<double>& strikes, double t);
  /// Spans between consecutive strikes longer than 1.6 × the median stride (the truth missed one).
  static std::vector<std::pair<double, double>> truthGaps(const std::vector<double>& strikes);
};

}  // namespace aspace::analysis
