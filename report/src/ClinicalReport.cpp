#include "ClinicalReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ReportAssets.h"
#include "aspace/analysis/BodyModel.h"

namespace aspace::report::clinical {
namespace {

using nlohmann::json;

double round3(double v) { return std::isfinite(v) ? std::round(v * 1e3) / 1e3 : 0.0; }

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(std::isfinite(v(i)) ? json(round3(v(i))) : json(nullptr));
  return a;
}

json timing(const EventTiming& e) {
  if (e.strides == 0) return nullptr;
  return {{"mean", e.meanPercent}, {"sd", e.sdPercent}, {"strides", e.strides}};
}

json performer(const ClinicalPerformer& p) {
  return {{"models", p.models},
          {"foot_off_source", p.eventSource},
          {"right_foot_off_pct", timing(p.rightFootOff)},
          {"left_foot_off_pct", timing(p.leftFootOff)},
          {"left_foot_strike_pct", timing(p.leftFootStrike)},
          {"unavailable", p.unavailable}};
}

double significantShare(const ClinicalCurve& c) {
  return c.significant.size() ? static_cast<double>(c.significant.count()) / static_cast<double>(c.significant.size()) : 0.0;
}

// Mean joint positions of a key-frame in the sagittal view: [forward (z), up (y)] or null.
json sagittal(const KeyFramePosture& k) {
  json j = json::array();
  for (int m = 0; m < analysis::kLandmarkCount; ++m)
    j.push_back((k.valid >> m) & 1u ? json::array({round3(k.joints(2, m)), round3(k.joints(1, m))}) : json(nullptr));
  return j;
}

}  // namespace

json summary(const ComparisonResult& r) {
  const ClinicalComparison& c = r.clinical;
  json j;
  j["computed"] = c.computed;
  j["note"] = c.note;
  j["conventions"] = "Plug-in Gait (docs/kinematics.md): flexion, adduction, internal rotation, dorsiflexion positive; "
                     "pelvis as the right side; foot progression toe-in positive";
  j["grid"] = "0-100 % of the gait cycle from the right foot strike, 101 samples, key-frame synchronised";
  j["alpha"] = c.alpha;
  j["performers"] = {{"a", performer(c.a)}, {"b", performer(c.b)}};
  json angles = json::array();
  for (const auto& curve : c.curves) {
    json e = {{"name", curve.name}, {"joint", curve.joint}, {"plane", curve.plane}, {"compared", curve.compared},
              {"strides_a", curve.stridesA}, {"strides_b", curve.stridesB}};
    if (!curve.note.empty()) e["note"] = curve.note;
    if (curve.compared) {
      e["rms_diff_deg"] = curve.rmsDifference;
      e["max_diff_deg"] = curve.maxAbsDifference;
      e["max_diff_pct"] = curve.maxDifferencePercent;
      e["rom_a_deg"] = curve.rangeA;
      e["rom_b_deg"] = curve.rangeB;
      e["significant_share"] = significantShare(curve);
      e["difference_deg"] = vec(curve.difference);
      e["difference_ci95_low_deg"] = vec(curve.lower);
      e["difference_ci95_high_deg"] = vec(curve.upper);
    }
    angles.push_back(e);
  }
  j["angles"] = angles;
  json kfs = json::array();
  for (std::size_t k = 0; k < std::max(c.a.keyFrames.size(), c.b.keyFrames.size()); ++k) {
    json e;
    e["number"] = k + 1;
    for (const auto* p : {&c.a, &c.b}) {
      if (k >= p->keyFrames.size()) continue;
      const auto& kf = p->keyFrames[k];
      e["pct"] = kf.percent;
      json joints = json::object();
      for (int m = 0; m < analysis::kLandmarkCount; ++m)
        if ((kf.valid >> m) & 1u)
          joints[std::string(analysis::jointName(m))] = {round3(kf.joints(0, m)), round3(kf.joints(1, m)), round3(kf.joints(2, m))};
      e[p == &c.a ? "a" : "b"] = {{"strides", kf.strides}, {"joints_m", joints}};
    }
    kfs.push_back(e);
  }
  j["keyframe_postures"] = kfs;
  return j;
}

std::string csvRows(const ComparisonResult& r) {
  std::ostringstream out;
  char line[256];
  for (int side = 0; side < 2; ++side) {
    std::string label = side == 0 ? r.a.label : r.b.label;
    std::replace(label.begin(), label.end(), ',', ';');
    for (const auto& c : r.clinical.curves) {
      const Eigen::VectorXd& mean = side == 0 ? c.meanA : c.meanB;
      const Eigen::VectorXd& sd = side == 0 ? c.sdA : c.sdB;
      if (mean.size() != r.clinical.percent.size()) continue;
      for (Eigen::Index i = 0; i < mean.size(); ++i) {
        std::snprintf(line, sizeof line, "%s,%s,%s,%.3f,%.6g,%.6g,%d\n", label.c_str(), c.joint.c_str(), c.plane.c_str(),
                      r.clinical.percent(i), mean(i), sd(i), side == 0 ? c.stridesA : c.stridesB);
        out << line;
      }
    }
  }
  return out.str();
}

json pageData(const ComparisonResult& r) {
  const ClinicalComparison& c = r.clinical;
  json j;
  j["computed"] = c.computed;
  j["note"] = c.note;
  j["percent"] = vec(c.percent);
  json curves = json::array();
  for (const auto& curve : c.curves) {
    json sig = json::array();
    for (Eigen::Index i = 0; i < curve.significant.size(); ++i) sig.push_back(curve.significant(i) ? 1 : 0);
    curves.push_back({{"name", curve.name}, {"joint", curve.joint}, {"plane", curve.plane}, {"compared", curve.compared},
                      {"note", curve.note}, {"na", curve.stridesA}, {"nb", curve.stridesB},
                      {"meanA", vec(curve.meanA)}, {"sdA", vec(curve.sdA)}, {"meanB", vec(curve.meanB)}, {"sdB", vec(curve.sdB)},
                      {"diff", vec(curve.difference)}, {"lo", vec(curve.lower)}, {"hi", vec(curve.upper)}, {"sig", sig},
                      {"rms", round3(curve.rmsDifference)}, {"max", round3(curve.maxAbsDifference)},
                      {"maxPct", round3(curve.maxDifferencePercent)}, {"romA", round3(curve.rangeA)}, {"romB", round3(curve.rangeB)},
                      {"share", round3(significantShare(curve))}});
  }
  j["curves"] = curves;
  json perf = json::array();
  for (const auto* p : {&c.a, &c.b}) {
    json kfs = json::array();
    for (const auto& k : p->keyFrames)
      kfs.push_back({{"number", k.keyFrame + 1}, {"pct", round3(k.percent)}, {"strides", k.strides}, {"joints", sagittal(k)}});
    perf.push_back({{"models", p->models}, {"source", p->eventSource}, {"rfo", timing(p->rightFootOff)},
                    {"lfo", timing(p->leftFootOff)}, {"lfs", timing(p->leftFootStrike)}, {"keyframes", kfs},
                    {"unavailable", p->unavailable}});
  }
  j["performers"] = perf;
  json bones = json::array();
  for (const auto& l : analysis::BodyModel::limbs()) bones.push_back({analysis::index(l.from), analysis::index(l.to)});
  bones.push_back({analysis::index(analysis::Joint::LeftAnkle), analysis::index(analysis::Joint::LeftHeel)});
  bones.push_back({analysis::index(analysis::Joint::RightAnkle), analysis::index(analysis::Joint::RightHeel)});
  bones.push_back({analysis::index(analysis::Joint::Pelvis), analysis::index(analysis::Joint::LeftHip)});
  bones.push_back({analysis::index(analysis::Joint::Pelvis), analysis::index(analysis::Joint::RightHip)});
  j["bones"] = bones;
  return j;
}

const char* sectionHtml() { return clinicalHtml(); }

const char* sectionScript() { return clinicalJs(); }

}  // namespace aspace::report::clinical
