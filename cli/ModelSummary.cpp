#include "ModelSummary.h"

#include <cstdio>
#include <map>
#include <string>

namespace aspace::cli {

std::string droppedKeyFrameReason(const analysis::ActionModel::DroppedKeyFrame& d, const analysis::ActionModel::Stability& st) {
  char line[256];
  std::snprintf(line, sizeof line,
                "key-frame %d of the detected, at %.1f %% of the cycle: present in %.0f %% of %d resamples, below the rule's %.0f %%",
                d.detectedIndex, d.gaitCyclePercent, 100 * d.stability.presence, st.resamples, 100 * st.minPresence);
  return line;
}

nlohmann::json modelSummaryJson(const analysis::ActionModel& model) {
  using nlohmann::json;
  const analysis::ASpace a = model.aspace();
  json j;
  j["variant"] = model.variant;
  j["dimension"] = model.dimension();
  j["strides_used"] = model.stridesUsed;
  j["postures"] = model.postureCount;
  j["m"] = model.m;
  j["variance_threshold"] = model.varianceThreshold;
  j["explained_variance"] = a.explainedVariance();
  j["eigenvalues"] = std::vector<double>(model.eigenvalues.data(), model.eigenvalues.data() + model.eigenvalues.size());
  json kfs = json::array();
  for (const auto& k : model.keyFrames)
    kfs.push_back({{"phase_pct", k.gaitCyclePercent},
                   {"phase_sd_pct", k.gaitCycleSpreadPercent},
                   {"arc", k.arc},
                   {"p", k.p},
                   {"mahalanobis", a.whitenedDistance(k.coords)}});
  j["keyframes"] = kfs;
  j["keyframe_rule"] = {{"min_prominence", model.keyFrameRule.minProminence},
                        {"min_separation", model.keyFrameRule.minSeparation},
                        {"min_key_frames", model.keyFrameRule.minKeyFrames}};
  auto heel = [](const analysis::HeelPeakPhase& h) {
    return h.known() ? json{{"phase_pct", 100 * h.phase}, {"sd_pct", 100 * h.sd}, {"strides", h.strides}} : json();
  };
  j["heel_peaks"] = {{"right", heel(model.rightHeelPeak)}, {"left", heel(model.leftHeelPeak)}};
  j["heel_troughs"] = {{"right", heel(model.rightHeelTrough)}, {"left", heel(model.leftHeelTrough)}};
  const auto& st = model.stability;
  if (st.resamples > 0) {
    json kf = json::array();
    for (std::size_t k = 0; k < st.keyFrames.size(); ++k)
      kf.push_back({{"phase_pct", k < model.keyFrames.size() ? model.keyFrames[k].gaitCyclePercent : 0.0},
                    {"presence", st.keyFrames[k].presence},
                    {"interval_pct", {st.keyFrames[k].lowPercent, st.keyFrames[k].highPercent}}});
    std::map<int, int> mCounts, kCounts;
    for (int v : st.m) ++mCounts[v];
    for (int v : st.keyFrameCounts) ++kCounts[v];
    json mc = json::object(), kc = json::object();
    for (auto [v, c] : mCounts) mc[std::to_string(v)] = c;
    for (auto [v, c] : kCounts) kc[std::to_string(v)] = c;
    const std::vector<int> detected = st.detectedIndex();
    for (std::size_t k = 0; k < kf.size(); ++k) kf[k]["detected_index"] = detected.empty() ? static_cast<int>(k) : detected[k];
    json dropped = json::array();
    for (const auto& d : st.dropped)
      dropped.push_back({{"detected_index", d.detectedIndex}, {"phase_pct", d.gaitCyclePercent}, {"p", d.p},
                         {"presence", d.stability.presence},
                         {"interval_pct", {d.stability.lowPercent, d.stability.highPercent}},
                         {"reason", droppedKeyFrameReason(d, st)}});
    j["stability"] = {{"resamples", st.resamples}, {"unit", "training trials, drawn with replacement"},
                      {"m", st.m}, {"m_counts", mc}, {"keyframe_counts", kc},
                      {"explained_variance", st.explainedVariance}, {"keyframes", kf},
                      {"unmatched_keyframes", st.unmatchedKeyFrames},
                      {"keyframe_presence_rule", st.minPresence > 0 ? json(st.minPresence) : json()},
                      {"detected_keyframes", static_cast<int>(st.keyFrames.size() + st.dropped.size())},
                      {"dropped_keyframes", dropped}};
  } else {
    j["stability"] = nullptr;
  }
  j["files"] = model.files;
  j["marker_sets"] = model.markerSets;
  json skipped = json::array();
  for (const auto& s : model.skipped) {
    json e = {{"file", s.source}, {"reason", s.reason}};
    if (s.index >= 0) e["stride_index"] = s.index;
    skipped.push_back(e);
  }
  j["skipped"] = skipped;
  json variants = json::array();
  for (const auto& v : model.variants)
    variants.push_back({{"variant", v.variant}, {"dimension", v.dimension()}, {"m", v.m},
                        {"explained_variance", v.aspace().explainedVariance()}, {"keyframes", v.keyFrameCount()},
                        {"strides_used", v.stridesUsed}});
  j["variants"] = variants;
  return j;
}

void printModelSummary(const analysis::ActionModel& model, std::ostream& out) {
  const analysis::ASpace a = model.aspace();
  char line[256];
  out << "variant " << model.variant << " (n = " << model.dimension() << "), marker sets";
  for (const auto& s : model.markerSets) out << " " << s;
  out << "\n";
  std::snprintf(line, sizeof line, "aSpace: m = %d of %d, explained variance %.4f (threshold %.2f), %lld postures\n",
                model.m, model.dimension(), a.explainedVariance(), model.varianceThreshold, model.postureCount);
  out << line;
  out << "strides used " << model.stridesUsed << " from " << model.files.size() << " file(s), skipped "
      << model.skipped.size() << "\n";
  out << "key-frames (" << model.keyFrameCount() << "):\n";
  for (int k = 0; k < model.keyFrameCount(); ++k) {
    const auto& kf = model.keyFrames[k];
    std::snprintf(line, sizeof line, "  %d  %5.1f %% of gait cycle (SD %.1f)  arc %.3f  p %.3f\n", k,
                  kf.gaitCyclePercent, kf.gaitCycleSpreadPercent, kf.arc, kf.p);
    out << line;
  }
  const auto& st = model.stability;
  if (st.resamples > 0) {
    std::map<int, int> mCounts, kCounts;
    for (int v : st.m) ++mCounts[v];
    for (int v : st.keyFrameCounts) ++kCounts[v];
    out << "stability over " << st.resamples << " resamples of the training trials: m";
    for (auto [v, c] : mCounts) out << " " << v << " (" << c << "x)";
    out << "; key-frames";
    for (auto [v, c] : kCounts) out << " " << v << " (" << c << "x)";
    out << "; " << st.unmatchedKeyFrames << " resampled key-frames matched none of the model's\n";
    const std::string keptBelow = " (kept below the rule: a p-action needs " + std::to_string(model.keyFrameRule.minKeyFrames) + " key-frames)";
    for (std::size_t k = 0; k < st.keyFrames.size() && k < model.keyFrames.size(); ++k) {
      std::snprintf(line, sizeof line, "  key-frame %zu at %5.1f %%: present in %3.0f %% of resamples, 95 %% interval [%.1f, %.1f] %%%s\n", k,
                    model.keyFrames[k].gaitCyclePercent, 100 * st.keyFrames[k].presence, st.keyFrames[k].lowPercent,
                    st.keyFrames[k].highPercent,
                    st.minPresence > 0 && st.keyFrames[k].presence < st.minPresence ? keptBelow.c_str() : "");
      out << line;
    }
    if (st.minPresence > 0) {
      std::snprintf(line, sizeof line, "key-frame presence rule: kept those present in >= %.0f %% of resamples; %zu of %zu detected dropped\n",
                    100 * st.minPresence, st.dropped.size(), st.keyFrames.size() + st.dropped.size());
      out << line;
    } else {
      out << "key-frame presence rule: not applied (every detected key-frame kept)\n";
    }
    for (const auto& d : st.dropped) out << "  dropped " << droppedKeyFrameReason(d, st) << "\n";
  } else {
    out << "stability: not measured (aspace train --bootstrap N)\n";
  }
  for (const auto* h : {&model.rightHeelPeak, &model.leftHeelPeak, &model.rightHeelTrough, &model.leftHeelTrough}) {
    const char* side = h == &model.rightHeelPeak || h == &model.rightHeelTrough ? "right" : "left";
    const char* what = h == &model.rightHeelPeak || h == &model.leftHeelPeak ? "peak" : "trough";
    if (h->known())
      std::snprintf(line, sizeof line, "%s heel %s at %5.1f %% of gait cycle (SD %.1f, %d strides)\n", side, what,
                    100 * h->phase, 100 * h->sd, h->strides);
    else
      std::snprintf(line, sizeof line, "%s heel %s: unknown (no heel-%s observations online)\n", side, what, what);
    out << line;
  }
  for (const auto& v : model.variants) {
    std::snprintf(line, sizeof line, "carries variant %s (n = %d): m = %d, explained variance %.4f, %d key-frames\n",
                  v.variant.c_str(), v.dimension(), v.m, v.aspace().explainedVariance(), v.keyFrameCount());
    out << line;
  }
  for (const auto& s : model.skipped)
    out << "skipped " << s.source << (s.index >= 0 ? " stride " + std::to_string(s.index) : std::string()) << ": "
        << s.reason << "\n";
}

}  // namespace aspace::cli
