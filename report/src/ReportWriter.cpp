#include "aspace/report/ReportWriter.h"

#include "ClinicalReport.h"
#include "ReportAssets.h"
#include "aspace/analysis/AngleUnits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace aspace::report {
namespace {

using nlohmann::json;

// Figures for the page are rounded (4 decimals of degrees/units), so the embedded data stays small.
double round4(double v) { return std::isfinite(v) ? std::round(v * 1e4) / 1e4 : 0.0; }

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(round4(v(i)));
  return a;
}

json columns(const Eigen::MatrixXd& M, int count) {
  json cols = json::array();
  for (int c = 0; c < std::min<int>(count, static_cast<int>(M.cols())); ++c) cols.push_back(vec(M.col(c)));
  return cols;
}

std::pair<std::string, std::string> limbAndAngle(const std::string& name) {
  const auto dot = name.find('.');
  if (dot == std::string::npos) return {name, ""};
  return {name.substr(0, dot), name.substr(dot + 1)};
}

// Samples of the synchronised grid sorted by % of gait cycle (0 = right foot strike).
std::vector<int> gaitOrder(const Eigen::VectorXd& pct) {
  std::vector<int> order(pct.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return pct(x) < pct(y); });
  return order;
}

Eigen::VectorXd reorder(const Eigen::VectorXd& v, const std::vector<int>& order) {
  if (v.size() != static_cast<Eigen::Index>(order.size())) return v;
  Eigen::VectorXd out(v.size());
  for (size_t i = 0; i < order.size(); ++i) out(i) = v(order[i]);
  return out;
}

json performerJson(const Performer& p) {
  json skipped = json::array();
  for (const auto& s : p.skipped) skipped.push_back({{"file", s.file}, {"reason", s.reason}});
  json walkers = json::array();
  for (const auto& w : p.walkers)
    walkers.push_back({{"name", w.name.empty() ? json() : json(w.name)}, {"known_from", w.source.empty() ? json() : json(w.source)},
                       {"file", w.file.empty() ? json() : json(w.file)}, {"trials", w.trials}, {"strides", w.strides}});
  return {{"label", p.label}, {"files", p.files}, {"strides_found", p.stridesFound},
          {"strides_synchronised", p.stridesSynchronised}, {"trials", p.trials}, {"skipped", skipped},
          {"own_paction", p.ownPActionNote}, {"unit", p.unit}, {"units", p.units}, {"walkers", walkers}};
}

json rankingJson(const std::vector<analysis::StrideComparison::Limb>& ranking) {
  json r = json::array();
  for (const auto& l : ranking)
    if (l.name != "u")
      r.push_back({{"limb", l.name}, {"rms_diff_deg", l.rmsDifference}, {"significant_share", l.significantShare},
                   {"offset_deg", l.offset}, {"shape_rms_deg", l.shapeRms},
                   {"dominant", l.offset > l.shapeRms ? "offset" : "shape"}});
  return r;
}

json interval(const analysis::StrideComparison::Interval& i) {
  if (!std::isfinite(i.low) || !std::isfinite(i.high)) return nullptr;
  return json::array({i.low, i.high});
}

json finiteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The lower-body limbs of the body model (BodyModel::limbsOf(LowerBody)); every other limb is upper body.
bool lowerBody(const std::string& limb) {
  return limb == "hip" || limb == "left_thigh" || limb == "right_thigh" || limb == "left_leg" || limb == "right_leg";
}

// How much of the squared RMS difference is constant offset, over all limb angles and per body half;
// rms² = offset² + shape² per angle, so the shares add up.
json offsetVersusShape(const ComparisonResult& r) {
  struct Acc { double rms2 = 0, off2 = 0, shape2 = 0; int angles = 0; };
  Acc all, upper, lower;
  for (const auto& d : r.dimensions) {
    if (!d.angular) continue;
    for (Acc* a : {&all, lowerBody(d.limb) ? &lower : &upper}) {
      a->rms2 += d.rmsDifference * d.rmsDifference;
      a->off2 += d.offset * d.offset;
      a->shape2 += d.shapeRms * d.shapeRms;
      ++a->angles;
    }
  }
  auto part = [](const Acc& a) -> json {
    if (a.angles == 0) return nullptr;
    return {{"angles", a.angles}, {"rms_diff_deg", std::sqrt(a.rms2 / a.angles)}, {"offset_deg", std::sqrt(a.off2 / a.angles)},
            {"shape_rms_deg", std::sqrt(a.shape2 / a.angles)}, {"offset_share", a.rms2 > 0 ? a.off2 / a.rms2 : 0.0}};
  };
  json j = {{"all", part(all)}, {"upper_body", part(upper)}, {"lower_body", part(lower)},
            {"about", "per body part: root mean square over its limb angles; offset_share = sum of offset^2 / sum of "
                      "rms_diff^2 (rms_diff^2 = offset^2 + shape_rms^2 for every angle)"}};
  const double share = all.rms2 > 0 ? all.off2 / all.rms2 : 0.0;
  j["dominant"] = share > 0.5 ? "offset" : "shape";
  char text[400];
  std::snprintf(text, sizeof text, "%s dominates: %.0f %% of the squared RMS difference over the %d limb angles is constant offset, %.0f %% shape",
                share > 0.5 ? "offset" : "shape", 100 * share, all.angles, 100 * (1 - share));
  std::string t = text;
  if (upper.angles && lower.angles) {
    const double su = std::sqrt(upper.shape2 / upper.angles), sl = std::sqrt(lower.shape2 / lower.angles);
    const double ru = std::sqrt(upper.rms2 / upper.angles), rl = std::sqrt(lower.rms2 / lower.angles);
    std::snprintf(text, sizeof text, "; RMS difference upper body %.1f° vs lower body %.1f°, shape alone %.1f° vs %.1f° (%s body differs more in shape)",
                  ru, rl, su, sl, su > sl ? "upper" : "lower");
    t += text;
  }
  j["text"] = t;
  return j;
}

json inferenceJson(const ComparisonResult& r) {
  const auto& i = r.inference;
  // Units: each performer's trials, or its walkers when it holds several walkers (Performer::unit).
  const std::string& ua = r.a.unit;
  const std::string& ub = r.b.unit;
  const std::string units = ua == ub ? ua + "s" : ua + "s of A, " + ub + "s of B";
  json j = {{"computed", i.computed}, {"units", units}, {"trials_a", r.a.trials}, {"trials_b", r.b.trials},
            {"strides_a", i.stridesA}, {"strides_b", i.stridesB}, {"bands", i.bands}, {"alpha", r.alpha},
            {"min_trials", 3}, {"unit_a", ua}, {"unit_b", ub}, {"units_a", i.trialsA}, {"units_b", i.trialsB}};
  j["reason"] = i.computed ? json(nullptr) : json(i.reason);
  j["method"] = "each unit's mean curve (a trial's strides, or a walker's when a performer holds several walkers) is one "
                "unit; Welch t of the unit means per sample; significance over the whole "
                "curve by permutation of the maximum |t| over units (family-wise error alpha per limb angle); "
                "intervals (95 %) of offset, shape, RMS and the difference curve by resampling units within each performer";
  if (i.computed) {
    j["permutations"] = i.permutations;
    j["exhaustive"] = i.exhaustive;
    j["smallest_p"] = i.smallestP;
    j["whole_body_threshold_t"] = i.overallThreshold;
    j["whole_body_p"] = i.overallPValue;
    j["bootstrap_resamples"] = i.bootstrapResamples;
  }
  return j;
}

std::string escapeHtml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

// A page template's @@name@@ slots replaced by their values; the values are not searched again, so
// the data and Chart.js may hold anything. In a script a slot sits in a comment, /*@@name@@*/, so
// the file stays valid JavaScript: the comment goes too. A slot without a value is a build defect
// (the templates are embedded), reported as such.
std::string fillTemplate(std::string_view text, std::initializer_list<std::pair<std::string_view, std::string_view>> values) {
  std::string out;
  std::size_t size = text.size();
  for (const auto& v : values) size += v.second.size();
  out.reserve(size);
  std::size_t pos = 0;
  for (std::size_t open; (open = text.find("@@", pos)) != std::string_view::npos;) {
    const std::size_t close = text.find("@@", open + 2);
    if (close == std::string_view::npos) break;
    const std::string_view name = text.substr(open + 2, close - open - 2);
    const auto value = std::find_if(values.begin(), values.end(), [&](const auto& v) { return v.first == name; });
    if (value == values.end()) throw std::logic_error("report page template: no value for @@" + std::string(name) + "@@");
    std::size_t start = open, end = close + 2;
    if (start >= pos + 2 && text.substr(start - 2, 2) == "/*" && text.substr(end, 2) == "*/") start -= 2, end += 2;
    out.append(text.substr(pos, start - pos)).append(value->second);
    pos = end;
  }
  out.append(text.substr(pos));
  return out;
}

// The Mahalanobis profile along the mean manifold, at p = 0..100 % of the stride.
json profileJson(const ComparisonResult& r) {
  const int S = static_cast<int>(r.mahalanobisProfile.size());
  Eigen::VectorXd p(S);
  for (int i = 0; i < S; ++i) p(i) = 100.0 * i / S;
  return {{"p", vec(p)}, {"d", vec(r.mahalanobisProfile)}};
}

json keyFramesJson(const ComparisonResult& r) {
  json kfs = json::array();
  for (size_t k = 0; k < r.keyFrameArcs.size(); ++k) {
    json coords = json::array();
    for (int c = 0; c < std::min<int>(3, static_cast<int>(r.referenceKeyFrames.cols())); ++c)
      coords.push_back(round4(r.referenceKeyFrames(k, c)));
    kfs.push_back({{"pct", round4(r.keyFramePhasePercent[k])}, {"arc", round4(r.keyFrameArcs[k])},
                   {"p", round4(k < r.keyFrameManifoldP.size() ? r.keyFrameManifoldP[k] : 0.0)},
                   {"d", round4(r.keyFrameMahalanobis[k])}, {"y", coords}});
  }
  return kfs;
}

json performersPageJson(const ComparisonResult& r) {
  json perf = json::array();
  for (const Performer* pp : {&r.a, &r.b}) {
    perf.push_back({{"label", pp->label}, {"postures", columns(pp->postureProjections, 3)},
                    {"paction", columns(pp->ownPAction, 3)}, {"note", pp->ownPActionNote},
                    {"strides", pp->stridesSynchronised}});
  }
  return perf;
}

// One limb angle's curves on the page, in gait order: both means and SDs, the significant samples and
// each performer's own p-action back-projected (degrees for angles; null when it has none).
json dimensionPageJson(const ComparisonResult& r, size_t i, const std::vector<int>& order) {
  const auto& d = r.dimensions[i];
  json sig = json::array();
  for (int u : order) sig.push_back(d.significant(u) ? 1 : 0);
  json own = json::array();
  for (const Performer* pp : {&r.a, &r.b}) {
    if (pp->ownPActionPosture.rows() == static_cast<Eigen::Index>(order.size()) &&
        static_cast<size_t>(pp->ownPActionPosture.cols()) > i) {
      Eigen::VectorXd c = pp->ownPActionPosture.col(i);
      if (d.angular) c *= analysis::kDegreesPerRadian;
      own.push_back(vec(reorder(c, order)));
    } else {
      own.push_back(nullptr);
    }
  }
  const auto [limb, angle] = limbAndAngle(d.name);
  return {{"name", d.name}, {"limb", limb}, {"angle", angle.empty() ? "height" : angle},
          {"angular", d.angular},
          {"meanA", vec(reorder(d.meanA, order))}, {"sdA", vec(reorder(d.sdA, order))},
          {"meanB", vec(reorder(d.meanB, order))}, {"sdB", vec(reorder(d.sdB, order))},
          {"sig", sig}, {"own", own}, {"rms", round4(d.rmsDifference)}, {"max", round4(d.maxAbsDifference)},
          {"romA", round4(d.rangeA)}, {"romB", round4(d.rangeB)}, {"share", round4(d.significantShare)}};
}

}  // namespace

json ReportWriter::summary(const ComparisonResult& r) {
  json j;
  j["model"] = r.modelPath;
  j["variant"] = r.variant;
  j["m"] = r.m;
  j["explained_variance"] = r.explainedVariance;
  json kfs = json::array();
  for (size_t k = 0; k < r.keyFrameArcs.size(); ++k)
    kfs.push_back({{"phase_pct", r.keyFramePhasePercent[k]}, {"arc", r.keyFrameArcs[k]}});
  j["keyframes"] = kfs;
  j["performers"] = {{"a", performerJson(r.a)}, {"b", performerJson(r.b)}};
  json limbs = json::array();
  for (const auto& d : r.dimensions) {
    const auto [limb, angle] = limbAndAngle(d.name);
    if (angle.empty()) continue;  // u (normalised pelvis height) is reported below, not as a limb angle
    const double maxPct = d.maxDifferenceSample < static_cast<int>(r.phasePercent.size()) ? r.phasePercent(d.maxDifferenceSample) : 0.0;
    limbs.push_back({{"limb", limb}, {"angle", angle}, {"rms_diff_deg", d.rmsDifference},
                     {"max_diff_deg", d.maxAbsDifference}, {"max_diff_phase", d.maxDifferencePhase},
                     {"max_diff_phase_pct", maxPct},
                     {"rom_a_deg", d.rangeA}, {"rom_b_deg", d.rangeB}, {"significant_share", d.significantShare},
                     {"offset_deg", d.offset}, {"shape_rms_deg", d.shapeRms},
                     {"dominant", std::abs(d.offset) > d.shapeRms ? "offset" : "shape"},
                     {"offset_ci95_deg", interval(d.offsetInterval)}, {"shape_rms_ci95_deg", interval(d.shapeInterval)},
                     {"rms_diff_ci95_deg", interval(d.rmsInterval)}, {"p_value", finiteOrNull(d.pValue)},
                     {"threshold_t", finiteOrNull(d.threshold)}});
  }
  j["limbs"] = limbs;
  for (const auto& d : r.dimensions)
    if (d.name == "u")
      j["pelvis_height"] = {{"rms_diff", d.rmsDifference}, {"max_diff", d.maxAbsDifference}, {"rom_a", d.rangeA},
                            {"rom_b", d.rangeB}, {"significant_share", d.significantShare},
                            {"offset", d.offset}, {"shape_rms", d.shapeRms},
                            {"unit", "pelvis height / leg length"}};
  j["ranking"] = rankingJson(r.ranking);
  j["ranking_by_offset"] = rankingJson(r.rankingByOffset);
  j["ranking_by_shape"] = rankingJson(r.rankingByShape);
  j["offset_vs_shape"] = offsetVersusShape(r);
  j["inference"] = inferenceJson(r);
  if (r.modelStability.resamples > 0) {
    json kf = json::array();
    for (std::size_t k = 0; k < r.modelStability.keyFrames.size() && k < r.keyFramePhasePercent.size(); ++k)
      kf.push_back({{"phase_pct", r.keyFramePhasePercent[k]}, {"presence", r.modelStability.keyFrames[k].presence},
                    {"interval_pct", {r.modelStability.keyFrames[k].lowPercent, r.modelStability.keyFrames[k].highPercent}}});
    json dropped = json::array();
    for (const auto& d : r.modelStability.dropped)
      dropped.push_back({{"detected_index", d.detectedIndex}, {"phase_pct", d.gaitCyclePercent}, {"presence", d.stability.presence},
                         {"interval_pct", {d.stability.lowPercent, d.stability.highPercent}}});
    j["model_stability"] = {{"resamples", r.modelStability.resamples}, {"m", r.modelStability.m},
                            {"keyframe_counts", r.modelStability.keyFrameCounts}, {"keyframes", kf},
                            {"keyframe_presence_rule", r.modelStability.minPresence > 0 ? json(r.modelStability.minPresence) : json()},
                            {"dropped_keyframes", dropped}};
  } else {
    j["model_stability"] = nullptr;
  }
  json al;
  for (const auto& a : r.alignments)
    al[a.method] = {{"residual_phase_variance", 0.5 * (a.residualVarianceA + a.residualVarianceB)},
                    {"residual_phase_variance_a", a.residualVarianceA},
                    {"residual_phase_variance_b", a.residualVarianceB},
                    {"mean_significant_share", a.meanSignificantShare}, {"inference", a.inference},
                    {"ranking", rankingJson(a.ranking)}};
  j["alignment"] = al;
  j["alpha"] = r.alpha;
  j["significance"] = r.inference.computed
                          ? "trials as units: permutation of the maximum Welch t over the whole curve, family-wise error alpha per limb angle"
                          : "none: " + r.inference.reason;
  j["clinical"] = clinical::summary(r);
  return j;
}

std::string ReportWriter::curvesCsv(const ComparisonResult& r) {
  std::ostringstream out;
  out << "performer,limb,angle,phase_pct,mean,sd,strides\n";
  char line[512];
  // 0, 1, ..., 100 % of the gait cycle (each stride resampled there before the statistics); the SD
  // is left empty when a performer has one stride (no band).
  for (int side = 0; side < 2; ++side) {
    const Performer& p = side == 0 ? r.a : r.b;
    std::string label = p.label;
    std::replace(label.begin(), label.end(), ',', ';');
    for (std::size_t k = 0; k < r.dimensions.size() && k < r.percentCurves.size(); ++k) {
      auto [limb, angle] = limbAndAngle(r.dimensions[k].name);
      if (angle.empty()) angle = "height";
      const Eigen::VectorXd& mean = side == 0 ? r.percentCurves[k].meanA : r.percentCurves[k].meanB;
      const Eigen::VectorXd& sd = side == 0 ? r.percentCurves[k].sdA : r.percentCurves[k].sdB;
      for (Eigen::Index i = 0; i < mean.size(); ++i) {
        char sdText[32] = "";
        if (p.stridesSynchronised > 1) std::snprintf(sdText, sizeof sdText, "%.6g", sd(i));
        std::snprintf(line, sizeof line, "%s,%s,%s,%.3f,%.6g,%s,%d\n", label.c_str(), limb.c_str(), angle.c_str(),
                      static_cast<double>(i), mean(i), sdText, p.stridesSynchronised);
        out << line;
      }
    }
  }
  out << clinical::csvRows(r);  // the clinical angles: limb = joint ("left_knee"), angle = plane, 0-100 %
  return out.str();
}

namespace {

// The page's data (embedded as JSON, read by report.js).
json pageData(const ComparisonResult& r) {
  const std::vector<int> order = gaitOrder(r.phasePercent);
  json data;
  data["labels"] = {r.a.label, r.b.label};
  data["summary"] = ReportWriter::summary(r);
  data["phase"] = vec(reorder(r.phasePercent, order));
  data["profile"] = profileJson(r);
  data["keyframes"] = keyFramesJson(r);
  data["manifold"] = columns(r.meanManifold, 3);
  data["reference_paction"] = columns(r.referencePAction, 3);
  data["performers"] = performersPageJson(r);
  json dims = json::array();
  for (size_t i = 0; i < r.dimensions.size(); ++i) dims.push_back(dimensionPageJson(r, i, order));
  data["dimensions"] = dims;
  data["clinical"] = clinical::pageData(r);
  return data;
}

}  // namespace

std::string ReportWriter::html(const ComparisonResult& r) {
  std::string payload = pageData(r).dump();
  // Inside <script>, "</" would end the element: JSON allows "\/" for "/".
  for (size_t pos = 0; (pos = payload.find("</", pos)) != std::string::npos; pos += 3) payload.replace(pos, 2, "<\\/");
  const std::string title = "aspace comparison: " + escapeHtml(r.a.label) + " vs " + escapeHtml(r.b.label);
  const std::string script = fillTemplate(reportJs(), {{"clinical_script", clinical::sectionScript()}});
  return fillTemplate(reportHtml(), {{"title", title},
                                     {"style", reportCss()},
                                     {"chartjs", chartJsSource()},
                                     {"data", payload},
                                     {"clinical_html", clinical::sectionHtml()},
                                     {"script", script}});
}

void ReportWriter::write(const ComparisonResult& result, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create directory (" + ec.message() + ")");
  const std::filesystem::path d(dir);
  writeFile(d / "summary.json", summary(result).dump(2) + "\n");
  writeFile(d / "curves.csv", curvesCsv(result));
  writeFile(d / "report.html", html(result));
}

}  // namespace aspace::report
