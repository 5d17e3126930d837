#pragma once
// cli — the comparison of two walkers in a trained model's aSpace, shared by `aspace compare` and
// `aspace demo` (docs/method.md §7-8, paper Sections 7-8): every stride synchronised to the model's
// key-frames by arc length; each performer's own p-action (Eqs. 16-17) synchronised likewise;
// per limb x angle mean ± SD over strides, Welch/BH significance, RMS/max/ROM, limb ranking; and
// the same comparison under linear time normalisation and DTW, with the phase variance each
// alignment leaves. Strides that cannot be synchronised are reported, never dropped silently.
#include <map>
#include <string>
#include <vector>

#include "TrainingJob.h"
#include "aspace/analysis/ActionModel.h"
#include "aspace/report/ComparisonResult.h"

namespace aspace::cli {

struct ComparisonLabels {
  std::string a = "A";
  std::string b = "B";
};

struct ComparisonOptions {
  std::string markerSet;     ///< preset or marker-set JSON file for reading the trials; empty = choose per file
  double rateHz = 0.0;       ///< trials' rate when their files state none (AMC)
  std::string subject;       ///< several subjects in a file: this one only
  double alpha = 0.05;       ///< FDR level of the pointwise test
  double dtwBand = 0.1;      ///< Sakoe-Chiba half-width (fraction) of the DTW baseline
  /// Synchroniser timing prior: weight of the squared phase gap to each key-frame's training phase,
  /// added to the whitened match cost. 0 = the paper's matching on aSpace distance alone. 3000 is
  /// calibrated by leaving one walker out (docs/comparison.md).
  double timingWeight = 3000.0;
  int maxPlottedPostures = 2500;  ///< per performer in the report's aSpace scatter (evenly thinned)
  std::string modelPath;     ///< shown in the outputs
  /// Walker of a file (`--walker FILE=NAME`), over the recording's subject and the CMU name rule
  /// (walkerOfTrial). A performer whose trials come from several walkers, one of them with several
  /// trials, is compared with its walkers as the units (clusters of trials), not its trials.
  std::map<std::string, std::string> walkers;
};

/// Strides of one performer, already cut (e.g. by collectStrides), with files left out so far.
struct PerformerStrides {
  std::string label;
  std::vector<std::string> files;
  std::vector<analysis::Stride> strides;
  std::vector<SkippedInput> skipped;
  /// Clinical angles, events and joints per stride, same order as strides; empty = the comparison
  /// has no clinical part (report::ComparisonResult::clinical says so).
  std::vector<ClinicalStride> clinical;
  /// Walker of each stride, same order ("" = not known); empty = none known (trials are the units).
  std::vector<std::string> walkers;
  std::vector<std::string> walkerSources;  ///< how each was known (TrialReport::walkerSource), same order
};

/// Compares two performers' strides. Throws JobError when a performer has fewer than 2 strides
/// that synchronise to the model (the message lists why strides were left out).
report::ComparisonResult compareStrides(const analysis::ActionModel& model, const PerformerStrides& a,
                                        const PerformerStrides& b, const ComparisonOptions& options = {},
                                        const Progress& progress = {});

/// Reads both performers' trials (in the model's posture variant, or in the lower-body twin's when
/// the trials cannot fill the model's and the model carries one), compares them and, when outDir
/// is not empty, writes summary.json, curves.csv and report.html there. Throws JobError.
report::ComparisonResult compareWalkers(const analysis::ActionModel& model, const std::vector<std::string>& filesA,
                                        const std::vector<std::string>& filesB, const ComparisonLabels& labels,
                                        const std::string& outDir, const ComparisonOptions& options = {},
                                        const Progress& progress = {});

}  // namespace aspace::cli
