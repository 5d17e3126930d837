#pragma once
// aspace::analysis — the offline path for one recording, end to end: marker set (auto-picked or
// given), up axis (given, else detected by UpAxisRule, else the file's declaration, else +y), resampling to 30 Hz, posture vectors, foot strikes and
// strides (from the file's right foot-strike events when there are at least two, else detected).
#include <optional>
#include <string>
#include <vector>

#include "aspace/analysis/FootStrikeDetector.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/PostureSequence.h"
#include "aspace/analysis/StrideSegmenter.h"
#include "aspace/analysis/UpAxisDetector.h"

namespace aspace::analysis {

struct TrialAnalysis {
  MarkerSetChoice marker_set;             ///< set == nullptr: no preset fits, nothing below is computed
  /// Every preset scored on the labels, best first (MarkerSetCatalog::rank); only the given set
  /// when the caller named one.
  std::vector<MarkerSetScore> marker_set_ranking;
  /// What was assumed or approximated (ambiguous labels, a set's approximations, an assumed axis).
  std::vector<std::string> warnings;
  UpAxis up_axis{};
  bool up_axis_detected = false;          ///< up_axis_source == Detected
  enum class UpAxisSource { Given, Detected, Declared, Assumed };
  UpAxisSource up_axis_source = UpAxisSource::Assumed;
  /// "given", "detected", "declared", "assumed" (+y: nothing else said anything).
  const char* upAxisSourceName() const;
  std::optional<PostureVariant> variant;  ///< none when the joints cover neither variant
  MarkerSequence resampled;               ///< markers at rate_hz (lab frame)
  PostureSequence postures;               ///< at rate_hz; row 0 at t0
  std::vector<FootStrike> detected_strikes;
  std::vector<StrideSpan> strides;
};

class TrialAnalyser {
 public:
  struct Options {
    const MarkerSet* marker_set = nullptr;  ///< nullptr: MarkerSetCatalog::choose
    LabelKind label_kind = LabelKind::Any;  ///< what the labels are (presets of another kind are not chosen)
    std::optional<UpAxis> up_axis;          ///< empty: detect
    char declared_up_axis = 0;              ///< the file's declaration ('x','y','z'; 0 = none): used
                                            ///< when detection cannot decide
    double rate_hz = 30.0;
    double max_gap_s = 0.1;
  };

  TrialAnalyser() = default;
  explicit TrialAnalyser(Options o) : options_(o) {}

  /// `t0`: time of row 0 of `markers` on the file clock; `right_strike_events`: the file's right
  /// foot-strike times on the same clock (may be empty).
  TrialAnalysis analyse(const MarkerSequence& markers, double t0,
                        const std::vector<double>& right_strike_events) const;

 private:
  Options options_{};
};

}  // namespace aspace::analysis
