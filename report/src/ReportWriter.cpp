#include "aspace/report/ReportWriter.h"

#include "ClinicalReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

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

std::string ReportWriter::html(const ComparisonResult& r) {
  const std::vector<int> order = gaitOrder(r.phasePercent);
  json data;
  data["labels"] = {r.a.label, r.b.label};
  data["summary"] = summary(r);
  data["phase"] = vec(reorder(r.phasePercent, order));
  const int S = static_cast<int>(r.mahalanobisProfile.size());
  Eigen::VectorXd p(S);
  for (int i = 0; i < S; ++i) p(i) = 100.0 * i / S;
  data["profile"] = {{"p", vec(p)}, {"d", vec(r.mahalanobisProfile)}};
  json kfs = json::array();
  for (size_t k = 0; k < r.keyFrameArcs.size(); ++k) {
    json coords = json::array();
    for (int c = 0; c < std::min<int>(3, static_cast<int>(r.referenceKeyFrames.cols())); ++c)
      coords.push_back(round4(r.referenceKeyFrames(k, c)));
    kfs.push_back({{"pct", round4(r.keyFramePhasePercent[k])}, {"arc", round4(r.keyFrameArcs[k])},
                   {"p", round4(k < r.keyFrameManifoldP.size() ? r.keyFrameManifoldP[k] : 0.0)},
                   {"d", round4(r.keyFrameMahalanobis[k])}, {"y", coords}});
  }
  data["keyframes"] = kfs;
  data["manifold"] = columns(r.meanManifold, 3);
  data["reference_paction"] = columns(r.referencePAction, 3);
  json perf = json::array();
  for (const Performer* pp : {&r.a, &r.b}) {
    perf.push_back({{"label", pp->label}, {"postures", columns(pp->postureProjections, 3)},
                    {"paction", columns(pp->ownPAction, 3)}, {"note", pp->ownPActionNote},
                    {"strides", pp->stridesSynchronised}});
  }
  data["performers"] = perf;
  json dims = json::array();
  for (size_t i = 0; i < r.dimensions.size(); ++i) {
    const auto& d = r.dimensions[i];
    json sig = json::array();
    for (int u : order) sig.push_back(d.significant(u) ? 1 : 0);
    json own = json::array();
    for (const Performer* pp : {&r.a, &r.b}) {
      if (pp->ownPActionPosture.rows() == static_cast<Eigen::Index>(order.size()) &&
          static_cast<size_t>(pp->ownPActionPosture.cols()) > i) {
        Eigen::VectorXd c = pp->ownPActionPosture.col(i);
        if (d.angular) c *= 180.0 / M_PI;
        own.push_back(vec(reorder(c, order)));
      } else {
        own.push_back(nullptr);
      }
    }
    const auto [limb, angle] = limbAndAngle(d.name);
    dims.push_back({{"name", d.name}, {"limb", limb}, {"angle", angle.empty() ? "height" : angle},
                    {"angular", d.angular},
                    {"meanA", vec(reorder(d.meanA, order))}, {"sdA", vec(reorder(d.sdA, order))},
                    {"meanB", vec(reorder(d.meanB, order))}, {"sdB", vec(reorder(d.sdB, order))},
                    {"sig", sig}, {"own", own}, {"rms", round4(d.rmsDifference)}, {"max", round4(d.maxAbsDifference)},
                    {"romA", round4(d.rangeA)}, {"romB", round4(d.rangeB)}, {"share", round4(d.significantShare)}});
  }
  data["dimensions"] = dims;
  data["clinical"] = clinical::pageData(r);
  std::string payload = data.dump();
  // Inside <script>, "</" would end the element: JSON allows "\/" for "/".
  for (size_t pos = 0; (pos = payload.find("</", pos)) != std::string::npos; pos += 3) payload.replace(pos, 2, "<\\/");

  const std::string title = "aspace comparison: " + escapeHtml(r.a.label) + " vs " + escapeHtml(r.b.label);
  std::string page;
  page.reserve(300000 + payload.size());
  page += "<!DOCTYPE html>\n<html lang=\"en\" data-rendered=\"pending\" data-charts=\"0\" data-errors=\"0\">\n<head>\n"
          "<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
          title + "</title>\n";
  page += R"css(<style>
:root { --a: #1f6fb2; --b: #d9541e; --ink: #1d2430; --muted: #5c6675; --line: #dde2ea; }
* { box-sizing: border-box; }
body { font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: var(--ink); margin: 0; background: #f6f7f9; }
header { background: #fff; border-bottom: 1px solid var(--line); padding: 18px 28px 12px; }
h1 { font-size: 22px; margin: 0 0 4px; }
h2 { font-size: 17px; margin: 28px 0 8px; }
h3 { font-size: 14px; margin: 0 0 4px; }
main { padding: 0 28px 40px; max-width: 1500px; }
.muted { color: var(--muted); }
.a { color: var(--a); font-weight: 600; } .b { color: var(--b); font-weight: 600; }
.cards { display: grid; grid-template-columns: repeat(auto-fit, minmax(230px, 1fr)); gap: 12px; margin-top: 16px; }
.card { background: #fff; border: 1px solid var(--line); border-radius: 8px; padding: 12px 14px; }
.card .big { font-size: 22px; font-weight: 650; }
.grid2 { display: grid; grid-template-columns: repeat(auto-fit, minmax(460px, 1fr)); gap: 14px; }
.grid3 { display: grid; grid-template-columns: repeat(3, 1fr); gap: 10px; }
.panel { background: #fff; border: 1px solid var(--line); border-radius: 8px; padding: 10px 12px; }
.panel canvas { width: 100% !important; }
.limb { margin-top: 14px; }
.limb h3 { font-size: 15px; }
table { border-collapse: collapse; background: #fff; width: 100%; font-variant-numeric: tabular-nums; }
th, td { border-bottom: 1px solid var(--line); padding: 4px 8px; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #eef1f5; font-weight: 600; }
.bar { display: inline-block; height: 9px; background: #8a5cd0; border-radius: 2px; vertical-align: middle; }
.note { font-size: 12.5px; color: var(--muted); margin: 4px 0 0; }
ul.skipped { margin: 4px 0; padding-left: 18px; font-size: 12.5px; }
</style>
)css";
  page += "<script>window.__errors = []; window.onerror = function (m) { window.__errors.push(String(m)); "
          "document.documentElement.setAttribute('data-errors', String(window.__errors.length)); };</script>\n";
  page += "<script>\n";
  page += chartJsSource();
  page += "\n</script>\n<script id=\"report-data\" type=\"application/json\">";
  page += payload;
  page += "</script>\n</head>\n<body>\n<header><h1>" + title + "</h1><div class=\"muted\" id=\"subtitle\"></div></header>\n";
  page += R"html(<main>
<div class="cards" id="cards"></div>
<h2>Which limbs differ</h2>
<p class="note">Limbs ranked by RMS difference of the mean curves (degrees, over the key-frame synchronised cycle), with the
share of the cycle where the difference is significant (trials as units: Welch t of the trial means, permutation of the
maximum over the whole curve, family-wise error &alpha; per limb angle).</p>
<div class="panel" id="inference-note"></div>
<div class="panel"><canvas id="chart-ranking" height="300"></canvas></div>
<div class="panel" style="overflow:auto; margin-top: 12px"><table id="ranking-table"></table></div>
<h2>Offset or shape?</h2>
<p class="note">Each limb angle's difference split into its constant offset (mean difference over the cycle, which a different
marker placement or skeleton calibration alone can produce) and its shape (RMS once the offset is removed); RMS&sup2; =
offset&sup2; + shape&sup2;. Per limb: root mean square over its three angles. Intervals: 95 %, resampling trials.</p>
<div class="panel" id="offset-shape-text"></div>
<div class="panel"><canvas id="chart-offset-shape" height="300"></canvas></div>
<div class="panel" style="overflow:auto; margin-top: 12px"><table id="offset-shape-table"></table></div>
<h2>The action model</h2>
<div class="grid2">
<div class="panel"><h3>Mahalanobis distance along the mean manifold (paper Fig. 5)</h3><canvas id="chart-profile" height="240"></canvas>
<p class="note">Corrected distance d = &Sigma; y<sub>k</sub><sup>2</sup>/&lambda;<sub>k</sub>; key-frames are its prominent maxima (the least likely postures).</p></div>
<div class="panel"><h3>Postures of both performers in the aSpace (paper Fig. 7)</h3><canvas id="chart-postures" height="240"></canvas>
<p class="note">First two aSpace coordinates of every synchronised posture; black: the model's mean manifold.</p></div>
<div class="panel"><h3>p-actions, coordinates 1-2 (paper Figs. 6, 8)</h3><canvas id="chart-paction12" height="240"></canvas></div>
<div class="panel"><h3>p-actions, coordinates 1-3</h3><canvas id="chart-paction13" height="240"></canvas></div>
</div>
<h2>Does key-frame synchronisation help?</h2>
<p class="note">The same comparison under three alignments of every stride. Residual phase variance: across-stride variance
left after aligning (aSpace units, summed over coordinates, mean over the cycle); lower = more timing removed.</p>
<div class="panel"><table id="alignment-table"></table></div>
)html";
  page += clinical::sectionHtml();
  page += R"html(<h2>Limb angles over the gait cycle (paper Fig. 9)</h2>
<p class="note">Mean &plusmn; SD over strides, each stride warped by its own key-frame warp; dashed: the curve back-projected from the
performer's own p-action. Grey background: difference significant. Purple dotted: the model's key-frames. 0 % = right foot strike.</p>
<div id="limbs"></div>
</main>
<script>
(function () {
  const D = JSON.parse(document.getElementById('report-data').textContent);
  const S = D.summary, L = D.labels;
  const CA = '#1f6fb2', CB = '#d9541e', CA_F = 'rgba(31,111,178,0.16)', CB_F = 'rgba(217,84,30,0.16)';
  const charts = [];
  Chart.defaults.animation = false;
  Chart.defaults.font.size = 11;
  Chart.defaults.maintainAspectRatio = false;
  const fmt = (v, d) => (v === null || v === undefined || !isFinite(v)) ? '–' : Number(v).toFixed(d);
  const el = (tag, attrs, html) => { const e = document.createElement(tag); Object.assign(e, attrs || {}); if (html !== undefined) e.innerHTML = html; return e; };
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c]));
  const pts = (xs, ys) => xs.map((x, i) => ({x: x, y: ys[i]}));
  function make(id, config) {
    const canvas = document.getElementById(id);
    canvas.parentElement.style.height = (canvas.getAttribute('height') || 200) + 'px';
    charts.push(new Chart(canvas, config));
  }
  const kfPct = D.keyframes.map((k) => k.pct);

  // Header and cards.
  document.getElementById('subtitle').textContent = 'model ' + S.model + ' · variant ' + S.variant + ' · m = ' + S.m +
    ' (explained variance ' + fmt(S.explained_variance, 3) + ') · ' + D.keyframes.length + ' key-frames at ' +
    kfPct.map((p) => fmt(p, 0) + '%').join(', ') + ' of the gait cycle';
  const cards = document.getElementById('cards');
  ['a', 'b'].forEach((side, i) => {
    const p = S.performers[side];
    let html = '<h3 class="' + side + '">' + esc(p.label) + '</h3><div class="big">' + p.strides_synchronised +
      ' strides</div><div class="muted">' + p.files.length + ' file(s); ' + p.strides_found + ' strides found, ' +
      p.strides_synchronised + ' synchronised</div><div class="muted">own p-action: ' + esc(p.own_paction) + '</div>' +
      '<div class="muted">units of inference: ' + p.units + ' ' + p.unit + '(s); walkers: ' +
      (p.walkers.some((w) => w.name != null) ? p.walkers.map((w) => esc(w.name == null ? 'unknown (' + w.file + ')' : w.name) + ' ' +
        w.trials + ' trial(s)').join(', ') : 'not known (each trial its own)') + '</div>';
    if (p.skipped.length) html += '<ul class="skipped">' + p.skipped.map((s) => '<li>' + esc(s.file) + ': ' + esc(s.reason) + '</li>').join('') + '</ul>';
    cards.appendChild(el('div', {className: 'card'}, html));
  });
  const top = S.ranking.slice(0, 3);
  cards.appendChild(el('div', {className: 'card'}, '<h3>Largest differences</h3>' + top.map((l) =>
    '<div><b>' + esc(l.limb.replace('_', ' ')) + '</b> ' + fmt(l.rms_diff_deg, 1) + '° RMS, ' + fmt(100 * l.significant_share, 0) + '% of cycle significant</div>').join('')));
  const ms = S.model_stability;
  cards.appendChild(el('div', {className: 'card'}, '<h3>Model stability</h3>' + (ms
    ? ms.resamples + ' resamples of the training trials: m ' + Math.min.apply(null, ms.m) + '–' + Math.max.apply(null, ms.m) +
      ', key-frames ' + Math.min.apply(null, ms.keyframe_counts) + '–' + Math.max.apply(null, ms.keyframe_counts) +
      ms.keyframes.map((k) => '<div>' + fmt(k.phase_pct, 1) + ' %: present in ' + fmt(100 * k.presence, 0) + ' %, [' +
        fmt(k.interval_pct[0], 1) + ', ' + fmt(k.interval_pct[1], 1) + '] %</div>').join('') +
      (ms.keyframe_presence_rule == null ? '<div class="muted">presence rule not applied: every detected key-frame kept</div>'
        : '<div class="muted">rule: key-frames present in &ge; ' + fmt(100 * ms.keyframe_presence_rule, 0) + ' % of resamples kept; ' +
          ms.dropped_keyframes.length + ' dropped</div>' +
          ms.dropped_keyframes.map((d) => '<div class="dropped">dropped: ' + fmt(d.phase_pct, 1) + ' % (detected key-frame ' + d.detected_index +
            '), present in ' + fmt(100 * d.presence, 0) + ' %, below the rule</div>').join(''))
    : '<div class="muted">not measured (aspace train --bootstrap N)</div>')));
  const al = S.alignment;
  if (al.keyframe && al.linear) cards.appendChild(el('div', {className: 'card'}, '<h3>Residual phase variance</h3>' +
    ['keyframe', 'linear', 'dtw'].filter((m) => al[m]).map((m) => '<div>' + m + ': <b>' + fmt(al[m].residual_phase_variance, 4) + '</b></div>').join('')));

  // Ranking chart and table.
  make('chart-ranking', {type: 'bar', data: {labels: S.ranking.map((l) => l.limb.replace('_', ' ')),
    datasets: [{label: 'RMS difference (°)', data: S.ranking.map((l) => l.rms_diff_deg), backgroundColor: '#8a5cd0'},
               {label: '% of cycle significant', data: S.ranking.map((l) => 100 * l.significant_share), backgroundColor: '#c9b6ea', xAxisID: 'x2'}]},
    options: {indexAxis: 'y', scales: {y: {ticks: {autoSkip: false}}, x: {title: {display: true, text: 'RMS difference (°)'}, position: 'bottom'},
      x2: {position: 'top', min: 0, max: 100, grid: {display: false}, title: {display: true, text: '% of cycle significant'}}}}});
  const byLimb = {};
  S.limbs.forEach((e) => { (byLimb[e.limb] = byLimb[e.limb] || {})[e.angle] = e; });
  const maxRms = Math.max.apply(null, S.ranking.map((l) => l.rms_diff_deg).concat([1e-9]));
  let t = '<tr><th>limb</th><th>RMS °</th><th></th><th>signif.</th>' + ['elevation', 'latitude', 'longitude'].map((a) =>
    '<th>' + a + ' RMS / max °</th><th>' + a + ' ROM <span class="a">' + esc(L[0]) + '</span> / <span class="b">' + esc(L[1]) + '</span> °</th>').join('') + '</tr>';
  S.ranking.forEach((l) => {
    t += '<tr><td>' + esc(l.limb.replace('_', ' ')) + '</td><td>' + fmt(l.rms_diff_deg, 2) + '</td><td style="width:90px"><span class="bar" style="width:' +
      Math.round(80 * l.rms_diff_deg / maxRms) + 'px"></span></td><td>' + fmt(100 * l.significant_share, 0) + '%</td>';
    ['elevation', 'latitude', 'longitude'].forEach((a) => {
      const e = (byLimb[l.limb] || {})[a];
      t += e ? '<td>' + fmt(e.rms_diff_deg, 1) + ' / ' + fmt(e.max_diff_deg, 1) + '</td><td>' + fmt(e.rom_a_deg, 1) + ' / ' + fmt(e.rom_b_deg, 1) + '</td>' : '<td>–</td><td>–</td>';
    });
    t += '</tr>';
  });
  document.getElementById('ranking-table').innerHTML = t;

  // Inference: what was possible, or why the comparison is descriptive.
  const inf = S.inference;
  document.getElementById('inference-note').innerHTML = inf.computed
    ? '<b>Inference</b> over ' + inf.units_a + ' ' + inf.unit_a + 's of <span class="a">' + esc(L[0]) + '</span> and ' + inf.units_b +
      ' ' + inf.unit_b + 's of <span class="b">' + esc(L[1]) + '</span> (' + inf.trials_a + ' / ' + inf.trials_b + ' trials, ' +
      inf.strides_a + ' / ' + inf.strides_b + ' strides): ' +
      inf.permutations + (inf.exhaustive ? ' relabellings (all)' : ' random relabellings') + ' of the ' + inf.units + ', smallest attainable p ' +
      fmt(inf.smallest_p, 4) + '; whole-body p ' + fmt(inf.whole_body_p, 4) + '; ' + inf.bootstrap_resamples + ' resamples of the ' +
      inf.units + ' for the intervals.'
    : '<b>Descriptive only</b>: ' + esc(inf.reason) + '. No part of the cycle is called significant.';
  // Offset vs shape: text, chart and table.
  const ovs = S.offset_vs_shape;
  document.getElementById('offset-shape-text').innerHTML = '<b>' + esc(ovs.text) + '.</b>';
  make('chart-offset-shape', {type: 'bar', data: {labels: S.ranking.map((l) => l.limb.replace('_', ' ')),
    datasets: [{label: 'offset (°)', data: S.ranking.map((l) => l.offset_deg), backgroundColor: '#b0a36b'},
               {label: 'shape RMS (°)', data: S.ranking.map((l) => l.shape_rms_deg), backgroundColor: '#3d8f74'}]},
    options: {indexAxis: 'y', scales: {y: {ticks: {autoSkip: false}}, x: {title: {display: true, text: 'degrees (limbs in RMS order)'}}}}});
  const ci = (c) => c ? ' <span class="muted">[' + fmt(c[0], 1) + ', ' + fmt(c[1], 1) + ']</span>' : '';
  let ot = '<tr><th>limb angle</th><th>RMS °</th><th>offset °</th><th>shape °</th><th>dominant</th><th>p (curve)</th><th>largest at % cycle</th></tr>';
  S.ranking.forEach((l) => ['elevation', 'latitude', 'longitude'].forEach((a) => {
    const e = (byLimb[l.limb] || {})[a]; if (!e) return;
    ot += '<tr><td>' + esc(l.limb.replace('_', ' ')) + ' ' + a + '</td><td>' + fmt(e.rms_diff_deg, 1) + ci(e.rms_diff_ci95_deg) + '</td><td>' +
      fmt(e.offset_deg, 1) + ci(e.offset_ci95_deg) + '</td><td>' + fmt(e.shape_rms_deg, 1) + ci(e.shape_rms_ci95_deg) + '</td><td>' + e.dominant +
      '</td><td>' + (e.p_value === null ? '–' : fmt(e.p_value, 3)) + '</td><td>' + fmt(e.max_diff_phase_pct, 0) + '</td></tr>'; }));
  const rk = (list, key) => list.slice(0, 4).map((l) => esc(l.limb.replace('_', ' ')) + ' ' + fmt(l[key], 1)).join(', ');
  ot += '<tr><td colspan="7" style="text-align:left">by RMS: ' + rk(S.ranking, 'rms_diff_deg') + ' · by offset: ' +
    rk(S.ranking_by_offset, 'offset_deg') + ' · by shape: ' + rk(S.ranking_by_shape, 'shape_rms_deg') + '</td></tr>';
  document.getElementById('offset-shape-table').innerHTML = ot;

  // Fig. 5: Mahalanobis profile with key-frames.
  make('chart-profile', {type: 'scatter', data: {datasets: [
    {label: 'd along the mean manifold', type: 'line', data: pts(D.profile.p, D.profile.d), borderColor: '#333', pointRadius: 0, borderWidth: 1.6},
    {label: 'key-frames', data: D.keyframes.map((k) => ({x: 100 * k.p, y: k.d})), pointRadius: 6, pointStyle: 'triangle', backgroundColor: '#8a5cd0', borderColor: '#8a5cd0'},
  ]}, options: {scales: {x: {type: 'linear', min: 0, max: 100, title: {display: true, text: 'p on the mean manifold (% of stride from right foot strike)'}},
    y: {title: {display: true, text: 'Mahalanobis distance d'}}}}});
  // Fig. 7: postures in the aSpace.
  const man = D.manifold;
  const closed = (cols, a, b) => cols.length > Math.max(a, b) ? pts(cols[a].concat([cols[a][0]]), cols[b].concat([cols[b][0]])) : [];
  make('chart-postures', {type: 'scatter', data: {datasets: [
    {label: L[0] + ' postures', data: D.performers[0].postures.length > 1 ? pts(D.performers[0].postures[0], D.performers[0].postures[1]) : [], backgroundColor: 'rgba(31,111,178,0.35)', pointRadius: 1.8},
    {label: L[1] + ' postures', data: D.performers[1].postures.length > 1 ? pts(D.performers[1].postures[0], D.performers[1].postures[1]) : [], backgroundColor: 'rgba(217,84,30,0.35)', pointRadius: 1.8},
    {label: 'mean manifold', type: 'line', data: closed(man, 0, 1), borderColor: '#111', borderWidth: 2, pointRadius: 0},
  ]}, options: {scales: {x: {title: {display: true, text: 'aSpace coordinate 1'}}, y: {title: {display: true, text: 'aSpace coordinate 2'}}}}});

  // Figs. 6, 8: p-actions.
  function pactionChart(id, a, b) {
    const ds = [{label: 'model p-action', type: 'line', data: closed(D.reference_paction, a, b), borderColor: '#111', borderWidth: 2, pointRadius: 0}];
    D.performers.forEach((p, i) => { if (p.paction.length > Math.max(a, b)) ds.push({label: p.label + ' own p-action', type: 'line',
      data: closed(p.paction, a, b), borderColor: i ? CB : CA, borderWidth: 2, pointRadius: 0, borderDash: [6, 3]}); });
    ds.push({label: 'key-frames', data: D.keyframes.filter((k) => k.y.length > Math.max(a, b)).map((k) => ({x: k.y[a], y: k.y[b]})),
      pointRadius: 6, pointStyle: 'triangle', backgroundColor: '#8a5cd0'});
    make(id, {type: 'scatter', data: {datasets: ds}, options: {scales: {x: {title: {display: true, text: 'aSpace coordinate ' + (a + 1)}},
      y: {title: {display: true, text: 'aSpace coordinate ' + (b + 1)}}}}});
  }
  pactionChart('chart-paction12', 0, 1);
  pactionChart('chart-paction13', 0, D.reference_paction.length > 2 ? 2 : 1);

  // Alignment table.
  let at = '<tr><th>alignment</th><th>residual phase variance ' + esc(L[0]) + '</th><th>' + esc(L[1]) + '</th><th>mean</th><th>mean share significant</th><th>top limbs (RMS °)</th></tr>';
  ['keyframe', 'linear', 'dtw'].forEach((m) => { const a = al[m]; if (!a) return;
    at += '<tr><td>' + (m === 'keyframe' ? 'key-frames + arc length' : m === 'linear' ? 'linear time normalisation' : 'DTW') + '</td><td>' +
      fmt(a.residual_phase_variance_a, 4) + '</td><td>' + fmt(a.residual_phase_variance_b, 4) + '</td><td>' + fmt(a.residual_phase_variance, 4) + '</td><td>' +
      fmt(100 * a.mean_significant_share, 0) + '%</td><td>' + a.ranking.slice(0, 3).map((l) => esc(l.limb.replace('_', ' ')) + ' ' + fmt(l.rms_diff_deg, 1)).join(', ') + '</td></tr>'; });
  document.getElementById('alignment-table').innerHTML = at;

  // Fig. 9: one row per limb (most different first), three angles.
  const sigShade = {id: 'sigShade', beforeDatasetsDraw(chart, args, opts) {
    const sig = opts.sig; if (!sig) return;
    const x = chart.scales.x, area = chart.chartArea, ctx = chart.ctx, ph = D.phase;
    ctx.save(); ctx.fillStyle = 'rgba(120,120,120,0.13)';
    for (let i = 0; i < sig.length; ++i) if (sig[i]) {
      const lo = i > 0 ? (ph[i - 1] + ph[i]) / 2 : ph[i], hi = i + 1 < ph.length ? (ph[i] + ph[i + 1]) / 2 : ph[i];
      ctx.fillRect(x.getPixelForValue(lo), area.top, Math.max(1, x.getPixelForValue(hi) - x.getPixelForValue(lo)), area.bottom - area.top);
    }
    // Key-frames of the model (training % of cycle): thin purple verticals.
    ctx.strokeStyle = 'rgba(138,92,208,0.55)'; ctx.setLineDash([2, 3]); ctx.lineWidth = 1;
    kfPct.forEach((p) => { const px = x.getPixelForValue(p); ctx.beginPath(); ctx.moveTo(px, area.top); ctx.lineTo(px, area.bottom); ctx.stroke(); });
    ctx.restore();
  }};
  Chart.register(sigShade);
  const limbsDiv = document.getElementById('limbs');
  const order = S.ranking.map((l) => l.limb);
  D.dimensions.forEach((d) => { if (order.indexOf(d.limb) < 0) order.push(d.limb); });
  let chartNo = 0;
  order.forEach((limb) => {
    const dims = D.dimensions.filter((d) => d.limb === limb);
    if (!dims.length) return;
    const rank = S.ranking.find((l) => l.limb === limb);
    const sec = el('div', {className: 'limb'});
    sec.appendChild(el('h3', {}, esc(limb === 'u' ? 'pelvis height (u)' : limb.replace('_', ' ')) +
      (rank ? ' <span class="muted">— ' + fmt(rank.rms_diff_deg, 1) + '° RMS, ' + fmt(100 * rank.significant_share, 0) + '% significant</span>' : '')));
    const row = el('div', {className: 'grid3'});
    sec.appendChild(row);
    limbsDiv.appendChild(sec);
    dims.forEach((d) => {
      const id = 'chart-dim-' + (chartNo++);
      const panel = el('div', {className: 'panel'});
      panel.appendChild(el('div', {className: 'muted'}, esc(d.angle) + ' · RMS ' + fmt(d.rms, 1) + ' · max ' + fmt(d.max, 1) +
        ' · ROM ' + fmt(d.romA, 1) + ' / ' + fmt(d.romB, 1) + (d.angular ? '°' : '')));
      const canvas = el('canvas', {id: id}); canvas.setAttribute('height', '170');
      panel.appendChild(canvas); row.appendChild(panel);
      const up = (m, s) => m.map((v, i) => v + s[i]), lo = (m, s) => m.map((v, i) => v - s[i]);
      // One stride on a side: its curve alone, no band (inference.bands is false).
      const band = (m, s, lab, fillC) => S.performers[lab].strides_synchronised > 1 ? [
        {label: 'SD+', data: pts(D.phase, up(m, s)), borderWidth: 0, pointRadius: 0, fill: false},
        {label: 'SD−', data: pts(D.phase, lo(m, s)), borderWidth: 0, pointRadius: 0, fill: '-1', backgroundColor: fillC}] : [];
      const ds = band(d.meanA, d.sdA, 'a', CA_F).concat([{label: L[0], data: pts(D.phase, d.meanA), borderColor: CA, borderWidth: 2, pointRadius: 0}],
        band(d.meanB, d.sdB, 'b', CB_F), [{label: L[1], data: pts(D.phase, d.meanB), borderColor: CB, borderWidth: 2, pointRadius: 0}]);
      d.own.forEach((c, i) => { if (c) ds.push({label: L[i] + ' p-action', data: pts(D.phase, c), borderColor: i ? CB : CA, borderWidth: 1.2, borderDash: [5, 3], pointRadius: 0}); });
      make(id, {type: 'line', data: {datasets: ds}, options: {
        plugins: {legend: {display: false}, sigShade: {sig: d.sig}},
        scales: {x: {type: 'linear', min: 0, max: 100, ticks: {stepSize: 20}, title: {display: true, text: '% gait cycle'}},
                 y: {title: {display: true, text: d.angular ? 'degrees' : 'u'}}}}});
    });
  });
  const legend = el('p', {className: 'note'}, '<span class="a">━ ' + esc(L[0]) + '</span> &nbsp; <span class="b">━ ' + esc(L[1]) +
    '</span> &nbsp; ' + (inf.bands ? 'bands ±1 SD' : 'no SD band: a performer has one stride') + ' · dashed: own p-action');
  limbsDiv.insertBefore(legend, limbsDiv.firstChild);

)html";
  page += clinical::sectionScript();
  page += R"html(
  // Render check for tests: every chart drawn with a non-empty canvas, no script error.
  const drawn = charts.filter((c) => c.canvas && c.canvas.width > 0 && c.canvas.height > 0 && c.data.datasets.length > 0).length;
  const root = document.documentElement;
  root.setAttribute('data-charts', String(charts.length));
  root.setAttribute('data-charts-drawn', String(drawn));
  root.setAttribute('data-rendered', drawn === charts.length && window.__errors.length === 0 ? 'ok' : 'failed');
})();
</script>
</body>
</html>
)html";
  return page;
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
