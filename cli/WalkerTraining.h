#pragma once
// Training and truth for the online commands (`aspace evaluate --train`, `aspace demo`): a
// full-body model through the shared training job (cli/TrainingJob), and the right foot strikes
// a trial is scored against (the file's events, else detected ones).
#include <iosfwd>
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"
#include "aspace/analysis/ActionModel.h"

namespace aspace::cli {

/// Trains a full-body model on every stride of `files` (trainFromFiles). Throws JobError.
analysis::ActionModel trainOnRecordings(const std::vector<std::string>& files, std::ostream* log = nullptr);

/// Right foot strikes to score a trial against, on the file clock; `source` says "events"
/// (annotated in the file) or "detected" (FootStrikeDetector on the offline postures).
std::vector<double> rightFootStrikes(const acquisition::Recording& recording, std::string& source);

}  // namespace aspace::cli
