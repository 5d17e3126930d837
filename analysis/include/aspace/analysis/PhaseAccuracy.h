#pragma once
// Scores a phase track against annotated right foot strikes (what `aspace evaluate` reports).
// Truth: phase rises linearly from 0 to 1 between consecutive annotated right foot strikes.
#include <vector>

namespace aspace::analysis {

struct PhaseAccuracyInput {
  std::vector<double> frame_time_s;  ///< time of every tracked frame, increasing
  std::vector<double> frame_phase;   ///< the tracker's phase at that frame (its best guess, even while acquiring)
  std::vector<double> annotated_strikes_s;  ///< right foot strikes from the file's events, increasing
  std::vector<double> completion_times_s;   ///< stride-completed events
  std::vector<int> keyframe_sequence;       ///< key-frame indices in the order the events came
  int keyframe_count = 0;
  double first_frame_s = 0;
  double acquired_s = -1;  ///< time of the first tracking-acquired event, -1 if never
};

struct PhaseAccuracyResult {
  double phase_rmse_pct = -1;       ///< over frames inside annotated strides (acquisition counts); -1: none
  double stride_start_error_ms = -1;  ///< median |strike − nearest completion|, -1: no strikes
  int missed_strides = 0;             ///< strikes with no completion within `miss_window_s`
  int annotated_strikes = 0;
  int frames_scored = 0;
  double acquire_s = -1;              ///< acquired − first frame; -1 if never acquired
  int keyframe_order_errors = 0;      ///< key-frame events that are not the successor of the previous one
};

class PhaseAccuracy {
 public:
  static PhaseAccuracyResult compute(const PhaseAccuracyInput& in, double miss_window_s = 0.2);
};

}  // namespace aspace::analysis
