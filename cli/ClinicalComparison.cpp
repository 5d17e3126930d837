#include "ClinicalComparison.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>

#include "ClinicalRecording.h"
#include "aspace/analysis/FootOffDetector.h"
#include "aspace/analysis/CurveStatistics.h"
#include "aspace/analysis/StrideComparison.h"

namespace aspace::cli {
namespace {

using analysis::kClinicalChannelCount;
using analysis::kLandmarkCount;
constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Label of the first of `names` the markers have (exactly or after a subject prefix), or -1.
int findMarker(const analysis::MarkerSequence& m, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    const std::string name(n);
    for (int i = 0; i < m.markerCount(); ++i) {
      const std::string& l = m.labels[static_cast<std::size_t>(i)];
      if (l == name || (l.size() > name.size() && l[l.size() - name.size() - 1] == ':' &&
                        l.compare(l.size() - name.size(), name.size(), name) == 0))
        return i;
    }
  }
  return -1;
}

// Values of `rows` (frames x channels) at fractional row x, linear; NaN outside or across a gap.
template <typename Row>
void interpolateRow(const Eigen::MatrixXd& rows, double x, Row&& out) {
  const Eigen::Index n = rows.rows();
  if (!(x >= 0) || n == 0 || x > static_cast<double>(n - 1)) {
    out.setConstant(nan_value);
    return;
  }
  const auto i = static_cast<Eigen::Index>(std::floor(x));
  const Eigen::Index j = std::min<Eigen::Index>(i + 1, n - 1);
  const double w = x - static_cast<double>(i);
  out = (1.0 - w) * rows.row(i) + w * rows.row(j);
}

std::vector<double> eventTimes(const acquisition::Recording& r, const char* label, const char* context) {
  std::vector<double> t;
  for (const auto& e : r.events)
    if (lower(e.label) == label && lower(e.context) == context) t.push_back(e.time_s);
  std::sort(t.begin(), t.end());
  return t;
}

// The event of `times` inside [start, end), as a stride phase; NaN when none.
double phaseIn(const std::vector<double>& times, double start, double end) {
  for (double t : times)
    if (t >= start && t < end) return (t - start) / (end - start);
  return nan_value;
}

report::EventTiming timing(const std::vector<double>& percents) {
  report::EventTiming e;
  e.strides = static_cast<int>(percents.size());
  if (percents.empty()) return e;
  e.meanPercent = std::accumulate(percents.begin(), percents.end(), 0.0) / e.strides;
  double v = 0;
  for (double p : percents) v += (p - e.meanPercent) * (p - e.meanPercent);
  e.sdPercent = e.strides > 1 ? std::sqrt(v / (e.strides - 1)) : 0.0;
  return e;
}

std::string planeOf(const std::string& channel) { return channel.substr(channel.rfind('_') + 1); }

std::string jointOf(int channel) { return std::string(analysis::clinicalJointName(analysis::clinicalJointOf(channel))); }

}  // namespace

std::vector<ClinicalStride> clinicalStrides(const acquisition::Recording& rec, const analysis::TrialAnalysis& a,
                                            double t0) {
  std::vector<ClinicalStride> out;
  if (a.strides.empty()) return out;
  const ClinicalRecording c = clinicalAngles(rec);
  std::vector<std::string> unavailable;
  for (int k = 0; k < analysis::kClinicalJointCount; ++k)
    if (!c.unavailable[k].empty())
      unavailable.push_back(rec.file + ": " + std::string(analysis::clinicalJointName(k)) + ": " + c.unavailable[k]);

  // Foot off: the file's events, else Zeni's rule on the toe and the pelvis at the file's rate.
  std::array<std::vector<double>, 2> footOff = {eventTimes(rec, "foot off", "right"), eventTimes(rec, "foot off", "left")};
  const std::vector<double> leftStrikes = eventTimes(rec, "foot strike", "left");
  std::array<std::string, 2> source = {"events", "events"};
  const int F = rec.frameCount();
  for (int side = 0; side < 2; ++side) {
    if (!footOff[side].empty()) continue;
    source[side] = "";
    const int toe = side == 0 ? findMarker(rec.markers, {"RTOE", "rfoot", "RightToe", "RightToeBase", "r_toe"})
                              : findMarker(rec.markers, {"LTOE", "lfoot", "LeftToe", "LeftToeBase", "l_toe"});
    if (toe < 0 || !a.marker_set.set) continue;
    Eigen::MatrixX3d toePath(F, 3), pelvisPath(F, 3);
    analysis::JointFrame jf;
    for (int f = 0; f < F; ++f) {
      toePath.row(f) = rec.markers.position(f, toe).transpose();
      a.marker_set.binding.computeJoints(rec.markers.positions.row(f).data(), jf);
      if (jf.isValid(analysis::Joint::Pelvis)) pelvisPath.row(f) = jf.at(analysis::Joint::Pelvis).transpose();
      else pelvisPath.row(f).setConstant(nan_value);
    }
    Eigen::Vector3d up = Eigen::Vector3d::Zero();
    up(a.up_axis.axis) = a.up_axis.sign;
    footOff[side] = analysis::FootOffDetector().detect(toePath, pelvisPath, up, rec.rate(), rec.timeOfRow(0));
    if (!footOff[side].empty()) source[side] = "detected";
  }

  const double rate = a.postures.rate_hz > 0 ? a.postures.rate_hz : 30.0;
  for (const auto& span : a.strides) {
    ClinicalStride s;
    s.model = c.model;
    s.unavailable = unavailable;
    const int n = span.last_frame - span.first_frame + 1;
    s.angles.resize(std::max(n, 0), kClinicalChannelCount);
    for (int f = 0; f < n; ++f) {
      const double t = t0 + (span.first_frame + f) / rate;
      interpolateRow(c.angles, (t - rec.timeOfRow(0)) * rec.rate(), s.angles.row(f));
      const int row = span.first_frame + f;
      s.joints.push_back(row < static_cast<int>(a.postures.joints.size()) ? a.postures.joints[static_cast<std::size_t>(row)]
                                                                           : analysis::JointFrame{});
    }
    s.rightFootOff = phaseIn(footOff[0], span.start_s, span.end_s);
    s.leftFootOff = phaseIn(footOff[1], span.start_s, span.end_s);
    s.leftFootStrike = phaseIn(leftStrikes, span.start_s, span.end_s);
    s.eventSource = source[0] == source[1] ? source[0] : source[0] + (source[0].empty() || source[1].empty() ? "" : "+") + source[1];
    out.push_back(std::move(s));
  }
  return out;
}

GaitCycleMap::GaitCycleMap(const analysis::ActionModel& model) {
  const int K = model.keyFrameCount();
  for (int k = 0; k < K; ++k) {
    s_.push_back(model.keyFrames[k].arc);
    double p = model.keyFrames[k].gaitCyclePercent;
    if (k > 0)
      while (p <= pct_.back()) p += 100.0;  // unroll the circular means
    pct_.push_back(p);
  }
  if (K > 0) {
    s_.push_back(1.0);
    pct_.push_back(pct_.front() + 100.0);
  }
}

double GaitCycleMap::percentOf(double s) const {
  if (s_.size() < 2) return nan_value;
  s -= std::floor(s);
  std::size_t k = 0;
  while (k + 2 < s_.size() && s >= s_[k + 1]) ++k;
  const double span = s_[k + 1] - s_[k];
  double v = pct_[k] + (span > 0 ? (s - s_[k]) / span : 0.0) * (pct_[k + 1] - pct_[k]);
  v = std::fmod(v, 100.0);
  return v < 0 ? v + 100.0 : v;
}

double GaitCycleMap::phaseOf(double percent) const {
  if (s_.size() < 2) return nan_value;
  double g = std::fmod(percent - pct_.front(), 100.0);
  if (g < 0) g += 100.0;
  g += pct_.front();
  std::size_t k = 0;
  while (k + 2 < pct_.size() && g >= pct_[k + 1]) ++k;
  const double span = pct_[k + 1] - pct_[k];
  const double s = s_[k] + (span > 0 ? (g - pct_[k]) / span : 0.0) * (s_[k + 1] - s_[k]);
  return s - std::floor(s);
}

ClinicalAccumulator::ClinicalAccumulator(const analysis::ActionModel& model) : map_(model) {
  for (const auto& k : model.keyFrames) keyFramePercent_.push_back(k.gaitCyclePercent);
  keySum_.assign(keyFramePercent_.size(), Eigen::Matrix<double, 3, kLandmarkCount>::Zero());
  keyCount_.assign(keyFramePercent_.size(), std::array<int, kLandmarkCount>{});
  keyStrides_.assign(keyFramePercent_.size(), 0);
}

void ClinicalAccumulator::add(const ClinicalStride& stride, const analysis::Synchroniser& sync, int trial) {
  const int F = static_cast<int>(stride.angles.rows());
  if (F < 2 || sync.info() != analysis::Synchroniser::Status::Ok) return;
  ++strides_;
  if (!stride.model.empty()) models_.insert(stride.model);
  if (!stride.eventSource.empty()) sources_.insert(stride.eventSource);
  unavailable_.insert(stride.unavailable.begin(), stride.unavailable.end());
  Eigen::MatrixXd samples(kSamples, kClinicalChannelCount);
  for (int i = 0; i < kSamples; ++i) {
    const double phi = sync.curvePhase(map_.phaseOf(100.0 * i / (kSamples - 1)));
    interpolateRow(stride.angles, phi * (F - 1), samples.row(i));
  }
  for (int c = 0; c < kClinicalChannelCount; ++c)
    if (samples.col(c).allFinite()) {
      curves_[static_cast<std::size_t>(c)].push_back(samples.col(c));
      trials_[static_cast<std::size_t>(c)].push_back(trial);
    }
  const auto percent = [&](double phase, std::vector<double>& into) {
    if (std::isfinite(phase)) into.push_back(map_.percentOf(sync.warp(phase)));
  };
  percent(stride.rightFootOff, rightOff_);
  percent(stride.leftFootOff, leftOff_);
  percent(stride.leftFootStrike, leftStrike_);
  // Key-frame postures: the stride's joints where it matched each key-frame.
  const Eigen::VectorXd& phases = sync.keyFramePhases();
  if (static_cast<int>(stride.joints.size()) != F) return;
  for (std::size_t k = 0; k < keySum_.size() && static_cast<Eigen::Index>(k) < phases.size(); ++k) {
    const double x = phases(static_cast<Eigen::Index>(k)) * (F - 1);
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, F - 1), j = std::min(i + 1, F - 1);
    const double w = x - i;
    bool any = false;
    for (int m = 0; m < kLandmarkCount; ++m)
      if (stride.joints[static_cast<std::size_t>(i)].isValid(m) && stride.joints[static_cast<std::size_t>(j)].isValid(m)) {
        keySum_[k].col(m) += (1.0 - w) * stride.joints[static_cast<std::size_t>(i)].position.col(m) +
                             w * stride.joints[static_cast<std::size_t>(j)].position.col(m);
        ++keyCount_[k][static_cast<std::size_t>(m)];
        any = true;
      }
    if (any) ++keyStrides_[k];
  }
}

report::ClinicalPerformer ClinicalAccumulator::performer() const {
  report::ClinicalPerformer p;
  for (const auto& m : models_) p.models += (p.models.empty() ? "" : ", ") + m;
  for (const auto& s : sources_) p.eventSource += (p.eventSource.empty() ? "" : ", ") + s;
  p.rightFootOff = timing(rightOff_);
  p.leftFootOff = timing(leftOff_);
  p.leftFootStrike = timing(leftStrike_);
  p.unavailable.assign(unavailable_.begin(), unavailable_.end());
  for (std::size_t k = 0; k < keySum_.size(); ++k) {
    report::KeyFramePosture kf;
    kf.keyFrame = static_cast<int>(k);
    kf.percent = keyFramePercent_[k];
    kf.strides = keyStrides_[k];
    for (int m = 0; m < kLandmarkCount; ++m)
      if (keyCount_[k][static_cast<std::size_t>(m)] > 0) {
        kf.joints.col(m) = keySum_[k].col(m) / keyCount_[k][static_cast<std::size_t>(m)];
        kf.valid |= 1u << m;
      }
    p.keyFrames.push_back(kf);
  }
  return p;
}

namespace {

// Mean and SD of one side's strides (left empty when it has none).
void clinicalMeanSd(const std::vector<Eigen::VectorXd>& v, Eigen::VectorXd& mean, Eigen::VectorXd& sd) {
  if (!v.empty()) analysis::curveMeanSd(v, mean, sd);
}

// A channel constant in every stride of both performers (a skeleton joint without that degree of
// freedom, such as the CMU knee's abduction) has nothing to compare: no variance, no test.
// "Constant" within 0.001°: the CMU knee's abduction varies by 3e-5° from rounding in the
// rotation chain, a thousandth of anything a clinician reads.
bool clinicalConstantEverywhere(const std::vector<Eigen::VectorXd>& ca, const std::vector<Eigen::VectorXd>& cb) {
  constexpr double kConstantWithinDeg = 1e-3;
  bool constant = true;
  for (const auto* set : {&ca, &cb})
    for (const auto& x : *set) constant = constant && (x.array() - ca.front()(0)).abs().maxCoeff() < kConstantWithinDeg;
  return constant;
}

// The compared channel's figures from its comparison (sample i sits at i % of the cycle).
void clinicalFromComparison(const analysis::StrideComparison& cmp, const Eigen::VectorXd& percent,
                            report::ClinicalCurve& curve) {
  const auto& d = cmp.dimensions().front();
  curve.compared = true;
  curve.meanA = d.meanA;
  curve.sdA = d.sdA;
  curve.meanB = d.meanB;
  curve.sdB = d.sdB;
  curve.difference = d.difference;
  curve.significant = d.significant;
  curve.rmsDifference = d.rmsDifference;
  curve.maxAbsDifference = d.maxAbsDifference;
  Eigen::Index worst = 0;
  d.difference.cwiseAbs().maxCoeff(&worst);
  curve.maxDifferencePercent = percent(worst);
  curve.rangeA = d.rangeA;
  curve.rangeB = d.rangeB;
  // The interval of the difference: resampling trials (none when the comparison is descriptive).
  curve.lower = d.differenceLow;
  curve.upper = d.differenceHigh;
  if (!cmp.inference().computed) curve.note = cmp.inference().reason;
}

// One clinical channel compared (or, when it cannot be, its bands and why not).
report::ClinicalCurve clinicalChannel(const ClinicalAccumulator& a, const ClinicalAccumulator& b, int c, double alpha,
                                      const Eigen::VectorXd& percent) {
  report::ClinicalCurve curve;
  curve.name = std::string(analysis::clinicalChannelName(c));
  curve.joint = jointOf(c);
  curve.plane = planeOf(curve.name);
  const auto& ca = a.curves()[static_cast<std::size_t>(c)];
  const auto& cb = b.curves()[static_cast<std::size_t>(c)];
  curve.stridesA = static_cast<int>(ca.size());
  curve.stridesB = static_cast<int>(cb.size());
  const bool oneSideEmpty = ca.empty() || cb.empty();
  if (oneSideEmpty || clinicalConstantEverywhere(ca, cb)) {
    clinicalMeanSd(ca, curve.meanA, curve.sdA);
    clinicalMeanSd(cb, curve.meanB, curve.sdB);
    curve.note = !oneSideEmpty ? "constant in every stride (the recording gives this joint no such movement)"
                 : ca.empty() && cb.empty()
                     ? "not available for either performer"
                     : "no stride with this angle on one side (" + std::to_string(ca.size()) + " / " + std::to_string(cb.size()) + ")";
    return curve;
  }
  std::vector<Eigen::MatrixXd> xa(ca.begin(), ca.end()), xb(cb.begin(), cb.end());
  analysis::StrideComparison::Options o;
  o.alpha = alpha;
  o.angular = {false};
  analysis::StrideComparison cmp(o);
  if (cmp.compute(xa, xb, {curve.name}, a.trials()[static_cast<std::size_t>(c)], b.trials()[static_cast<std::size_t>(c)]).info() !=
      analysis::StrideComparison::Status::Ok) {
    curve.note = "comparison failed";
    return curve;
  }
  clinicalFromComparison(cmp, percent, curve);
  return curve;
}

}  // namespace

report::ClinicalComparison compareClinical(const ClinicalAccumulator& a, const ClinicalAccumulator& b, double alpha) {
  report::ClinicalComparison out;
  out.alpha = alpha;
  out.a = a.performer();
  out.b = b.performer();
  out.percent = Eigen::VectorXd::LinSpaced(ClinicalAccumulator::kSamples, 0.0, 100.0);
  bool any = false;
  for (int c = 0; c < kClinicalChannelCount; ++c) {
    out.curves.push_back(clinicalChannel(a, b, c, alpha, out.percent));
    any = any || out.curves.back().compared;
  }
  out.computed = any;
  if (!any) out.note = "no clinical angle is available for both performers (at least 2 strides each)";
  return out;
}

}  // namespace aspace::cli
