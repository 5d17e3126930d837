#pragma once
// One recording through the online SessionTracker, causally, exactly as `aspace capture` would feed
// it (FileFrameSource at 30 Hz), scored against every truth the file has (docs/accuracy.md):
// - "events": the file's annotated right foot strikes (at least two);
// - "kinematic": VerticalContactDetector on the landmarks' heights at the file's own rate (a signal
//   the tracker never fuses).
// The primary truth is "events" when present, else "kinematic". Used by `aspace evaluate` and by
// its accuracy suite (AccuracySuite).
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"
#include "aspace/analysis/MarkerSet.h"
#include "aspace/analysis/OnlineModel.h"
#include "aspace/analysis/PhaseAccuracy.h"
#include "aspace/analysis/PhaseTracker.h"

namespace aspace::cli {

/// Everything a trial can be scored against, on the file clock.
struct TrialTruth {
  std::vector<double> annotated_strikes[2];  ///< [0] right, [1] left (file events)
  std::vector<double> annotated_offs[2];
  std::vector<double> kinematic_strikes[2];  ///< VerticalContactDetector
  bool kinematic_heel[2] = {false, false};   ///< landmark used: heel (else ankle)
  std::string kinematic_problem;             ///< why there is no kinematic truth ("" when there is)
  bool hasAnnotated() const { return annotated_strikes[0].size() >= 2; }
};

/// Both truths of a recording.
TrialTruth trialTruth(const acquisition::Recording& recording);

/// The kinematic truth against the file's annotated strikes, both feet (null when none are
/// annotated): errors in ms, share of a stride, and a flag when they disagree by more than 10 % of
/// a stride or an annotated strike has no kinematic one within half a stride.
nlohmann::json truthCheck(const TrialTruth& truth);

/// One causal pass of the tracker over a recording.
struct TrackerRun {
  analysis::PhaseAccuracyInput track;  ///< frames, phases, completions, key-frames, first lock (no truth)
  std::vector<double> detected_strikes[2], detected_offs[2];  ///< the tracker's foot events, [0] right
  std::vector<analysis::PhaseEstimate> estimates;              ///< every frame (for --trace)
  std::string marker_set;
  std::string variant;  ///< the posture variant tracked (the model's, or its lower-body twin)
  int frames = 0;
  std::uint64_t heel_observations = 0;
};

/// `marker_set` null: the preset chosen offline with every marker's samples at hand, as capture
/// does; throws std::invalid_argument when none resolves the pelvis, or when the labels cannot give
/// the model's posture (the message names the missing joints and what would serve).
TrackerRun runTracker(const std::shared_ptr<const analysis::OnlineModel>& model, const acquisition::Recording& recording,
                      const analysis::MarkerSet* marker_set = nullptr);

/// The metrics of one run against one truth (JSON field names of `aspace evaluate --json`).
nlohmann::json scoreAgainst(const TrackerRun& run, const std::vector<double>& truth_strikes, int keyframe_count);

/// The whole per-trial object of `aspace evaluate --json`: the primary truth's metrics at the top
/// level (the fields of earlier versions), then "by_truth", "truth_check" and "detectors".
/// `trace` (may be null) receives one CSV row per frame.
nlohmann::json evaluateTrial(const std::shared_ptr<const analysis::OnlineModel>& model, const std::string& path,
                             std::ostream* trace);
/// The same on a recording already read and its truth.
/// Adds "subject", "variant" and "warnings" (the reader's). `marker_set` as for runTracker.
nlohmann::json evaluateRecording(const std::shared_ptr<const analysis::OnlineModel>& model,
                                 const acquisition::Recording& recording, const TrialTruth& truth, std::ostream* trace,
                                 const analysis::MarkerSet* marker_set = nullptr);

/// Header of the --trace CSV.
extern const char* const kTraceHeader;

}  // namespace aspace::cli
