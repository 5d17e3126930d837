#include "MarkerSetReport.h"

namespace aspace::cli {

using nlohmann::json;

std::vector<std::string> labelsUsed(const analysis::MarkerSetBinding& b, int joint, const std::vector<std::string>& labels) {
  std::vector<std::string> out;
  const auto& alts = b.alternatives(joint);
  if (alts.empty()) return out;
  for (const auto& t : alts.front())
    if (t.marker >= 0 && static_cast<std::size_t>(t.marker) < labels.size()) out.push_back(labels[static_cast<std::size_t>(t.marker)]);
  return out;
}

json scoreJson(const analysis::MarkerSetScore& s, const std::vector<std::string>& labels) {
  json j;
  j["name"] = s.set->name();
  j["kind"] = std::string(analysis::labelKindName(s.set->kind()));
  j["resolved"] = s.resolved;
  j["unresolved"] = s.unresolved;
  j["synonym_matches"] = s.binding.synonymTerms();
  j["eligible"] = s.eligible;
  if (!s.why_not.empty()) j["why_not"] = s.why_not;
  json joints = json::object();
  json missing = json::array();
  for (int k = 0; k < analysis::kLandmarkCount; ++k) {
    const auto used = labelsUsed(s.binding, k, labels);
    if (!used.empty())
      joints[std::string(analysis::jointName(k))] = used;
    else if (k < analysis::kJointCount)
      missing.push_back(std::string(analysis::jointName(k)));
  }
  j["joints"] = joints;
  j["missing"] = missing;
  j["approximations"] = s.set->approximations();
  j["notes"] = s.binding.notes();
  return j;
}

std::string markerSetFileHint(const std::string& file) {
  return "write a marker-set file naming the markers of the missing joints: `aspace marker-set suggest " + file +
         " --out SET.json` starts one with the best guesses filled in (format in docs/body-model.md), then give "
         "--marker-set SET.json";
}

json resolutionJson(const analysis::TrialAnalysis& a, const std::vector<std::string>& labels) {
  json j;
  const auto& ranking = a.marker_set_ranking;
  j["winner"] = nullptr;
  j["runner_up"] = nullptr;
  std::size_t next = 0;
  if (!ranking.empty() && a.marker_set.set) {
    j["winner"] = scoreJson(ranking.front(), labels);
    next = 1;
  }
  // The runner-up: the next preset that resolves anything at all.
  for (std::size_t i = next; i < ranking.size(); ++i)
    if (ranking[i].resolved > 0) {
      j["runner_up"] = scoreJson(ranking[i], labels);
      break;
    }
  json scores = json::array();
  for (const auto& s : ranking) {
    json e = {{"name", s.set->name()}, {"resolved", s.resolved}, {"unresolved", s.unresolved},
              {"synonym_matches", s.binding.synonymTerms()}, {"eligible", s.eligible}};
    if (!s.why_not.empty()) e["why_not"] = s.why_not;
    scores.push_back(e);
  }
  j["scores"] = scores;
  return j;
}

}  // namespace aspace::cli
