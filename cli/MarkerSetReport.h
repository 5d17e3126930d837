#pragma once
// cli — how a recording's labels were resolved, said in full: every preset's score, the winner
// and the runner-up with the joints each resolves and the labels it used, what is missing, and
// how to write a marker-set file when nothing fits. Shared by inspect, marker-set suggest, compat.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "aspace/analysis/TrialAnalyser.h"

namespace aspace::cli {

/// {"name", "kind", "resolved", "unresolved", "synonym_matches", "eligible", "why_not"?,
///  "joints": {joint: [labels of the first alternative]}, "missing": [joints], "approximations" (the
///  set's), "notes" (what the labels made it approximate or choose)}.
nlohmann::json scoreJson(const analysis::MarkerSetScore& score, const std::vector<std::string>& labels);
/// {"winner": scoreJson | null, "runner_up": scoreJson | null, "scores": [short form per preset],
///  "hint": "how to write a marker-set file" when the winner misses joints}.
nlohmann::json resolutionJson(const analysis::TrialAnalysis& analysis, const std::vector<std::string>& labels);
/// Labels of the first alternative of `joint` in the binding ("" when unresolved).
std::vector<std::string> labelsUsed(const analysis::MarkerSetBinding& binding, int joint,
                                    const std::vector<std::string>& labels);
/// The sentence on writing a marker-set file for joints that no preset resolves.
std::string markerSetFileHint(const std::string& file);

}  // namespace aspace::cli
