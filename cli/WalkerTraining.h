#pragma once
// Training for the online commands (`aspace evaluate --train`, its accuracy suite, `aspace demo`):
// a model through the shared training job (cli/TrainingJob).
#include <iosfwd>
#include <string>
#include <vector>

#include "aspace/analysis/ActionModel.h"

namespace aspace::cli {

/// Trains a model (variant "full" or "lower") on every stride of `files` (trainFromFiles). Throws JobError.
analysis::ActionModel trainOnRecordings(const std::vector<std::string>& files, std::ostream* log = nullptr,
                                        const std::string& variant = "full");

}  // namespace aspace::cli
