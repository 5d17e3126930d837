#pragma once
// `aspace evaluate --suite data/splits.json`: the accuracy benchmark of docs/accuracy.md. Reads the
// held-out protocol (walkers, tuning walkers, minimum strides, runs), trains one model per held-out
// walker or per source as each run says, tracks every trial of every scored walker with
// TrialEvaluation and prints, per run and per truth (annotated strikes, kinematic contacts), each
// walker's and the pooled figures as Markdown: phase RMSE, stride-start error (median, p95, signed),
// missed and extra strides, acquire time; then the kinematic truth against every annotation and
// the tracker's foot-event detectors against the annotations.
//
// `--suite-json FILE` writes the same figures as JSON; `--against FILE` compares them with figures
// committed earlier (docs/accuracy.json) and fails when one is worse by more than its tolerance
// (kTolerances in AccuracySuite.cpp, listed in docs/accuracy.md). `--tuning` scores the tuning
// walkers instead, each with a model of the other tuning walkers only: what parameters are
// calibrated on; the held-out walkers are never seen.
#include <iosfwd>
#include <string>
#include <vector>

#include "aspace/analysis/PhaseReferenceBuilder.h"

namespace aspace::cli {

struct SuiteOptions {
  std::string splits;             ///< data/splits.json
  std::vector<std::string> runs;  ///< names of the runs to do (empty: every run)
  bool tuning = false;            ///< leave one tuning walker out among the tuning walkers only
  analysis::TrackerCalibration calibration;
  std::string json_out;           ///< write the figures here as JSON
  std::string against;            ///< committed figures to compare with
  std::string command;            ///< the command line, printed with the tables
};

/// Prints the Markdown report on `out`, progress on `log`. Returns 0, or 1 when --against finds a
/// figure worse than committed. Throws std::runtime_error naming the splits file on bad input.
int runAccuracySuite(const SuiteOptions& options, std::ostream& out, std::ostream& log);

}  // namespace aspace::cli
