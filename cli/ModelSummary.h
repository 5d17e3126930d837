#pragma once
// cli — the JSON and text summaries of an action model printed by `aspace train` and
// `aspace model show` (field names are the interface: strides_used, postures, m,
// explained_variance, keyframes[{phase_pct, arc}], skipped[{file, reason}], ...).
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "aspace/analysis/ActionModel.h"

namespace aspace::cli {

nlohmann::json modelSummaryJson(const analysis::ActionModel& model);
void printModelSummary(const analysis::ActionModel& model, std::ostream& out);
/// Why the presence rule dropped a key-frame ("key-frame 5 of the detected, at 82.6 % ...: present in
/// 75 % of 8 resamples, below the rule's 80 %"): model show, its --json and the comparison report.
std::string droppedKeyFrameReason(const analysis::ActionModel::DroppedKeyFrame& d, const analysis::ActionModel::Stability& st);

}  // namespace aspace::cli
