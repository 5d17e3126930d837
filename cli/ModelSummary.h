#pragma once
// cli — the JSON and text summaries of an action model printed by `aspace train` and
// `aspace model show` (field names are the interface: strides_used, postures, m,
// explained_variance, keyframes[{phase_pct, arc}], skipped[{file, reason}], ...).
#include <nlohmann/json.hpp>
#include <ostream>

#include "aspace/analysis/ActionModel.h"

namespace aspace::cli {

nlohmann::json modelSummaryJson(const analysis::ActionModel& model);
void printModelSummary(const analysis::ActionModel& model, std::ostream& out);

}  // namespace aspace::cli
