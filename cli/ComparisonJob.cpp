#include "ComparisonJob.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/CurveBand.h"
#include "aspace/analysis/DtwAligner.h"
#include "aspace/analysis/LinearTimeNormaliser.h"
#include "aspace/analysis/StrideComparison.h"
#include "aspace/analysis/StrideManifold.h"
#include "aspace/analysis/Synchroniser.h"
#include "aspace/report/ReportWriter.h"

namespace aspace::cli {
namespace {

using namespace aspace::analysis;

const char* manifoldReason(StrideManifold::Status s) {
  switch (s) {
    case StrideManifold::Status::TooFewValidFrames: return "too few valid frames for a manifold";
    case StrideManifold::Status::EndpointInvalid: return "a foot-strike frame (first or last) is invalid";
    case StrideManifold::Status::NonFinite: return "non-finite posture values";
    default: return "manifold not computed";
  }
}

const char* syncReason(Synchroniser::Status s) {
  switch (s) {
    case Synchroniser::Status::NoCorrespondence: return "no key-frame correspondence (no monotone match of the model's key-frames)";
    case Synchroniser::Status::InvalidCurve:
      return "no key-frame correspondence: its aSpace curve has no length (no movement) or is not finite";
    case Synchroniser::Status::DimensionMismatch: return "aSpace dimension differs from the model's";
    case Synchroniser::Status::InvalidReference: return "the model's key-frames are not a valid reference";
    default: return "not synchronised";
  }
}

struct Aligned {
  std::vector<Eigen::MatrixXd> syncY, syncX;      // per stride: 100 x m, 100 x n
  std::vector<Eigen::MatrixXd> linearY, linearX;  // per stride: 101 x m, 101 x n
  std::vector<Stride> used;
  std::vector<int> trials;                        // per used stride: index of its trial (file)
  std::vector<int> units;                         // per used stride: its unit of inference (trial or walker)
  Eigen::MatrixXd projections;                    // valid postures of the used strides, first 3 coords
};

// Walkers as the units when the trials come from several walkers and one of them walked several:
// strides of one walker are not independent either. Decided on the trials given; a trial of no
// known walker is its own walker. Otherwise (one walker, or one trial each) the trials are the units.
// Returns each source's walker key; sets out.unit.
std::map<std::string, std::string> cjWalkerOfSource(const PerformerStrides& in, report::Performer& out) {
  std::map<std::string, std::string> clusterOf;
  std::map<std::string, std::set<std::string>> trialsOfWalker;
  for (std::size_t i = 0; i < in.strides.size(); ++i) {
    const std::string& w = i < in.walkers.size() ? in.walkers[i] : std::string();
    const std::string key = w.empty() ? "\x01" + in.strides[i].source : w;
    clusterOf.emplace(in.strides[i].source, key);
    trialsOfWalker[key].insert(in.strides[i].source);
  }
  const bool several = std::any_of(trialsOfWalker.begin(), trialsOfWalker.end(), [](const auto& w) { return w.second.size() > 1; });
  out.unit = trialsOfWalker.size() >= 2 && several ? "walker" : "trial";
  return clusterOf;
}

// Who walked stride i (an unknown walker is listed per trial, with its file): counts its trial and stride.
void cjCountWalker(const PerformerStrides& in, std::size_t i, report::Performer& out,
                   std::vector<std::set<std::string>>& walkerTrials) {
  const std::string& source = in.strides[i].source;
  const std::string w = i < in.walkers.size() ? in.walkers[i] : std::string();
  auto it = std::find_if(out.walkers.begin(), out.walkers.end(),
                         [&](const report::Performer::Walker& x) { return w.empty() ? x.file == source : x.name == w; });
  if (it == out.walkers.end()) {
    out.walkers.push_back({w, w.empty() ? std::string() : (i < in.walkerSources.size() ? in.walkerSources[i] : std::string()),
                           w.empty() ? source : std::string(), 0, 0});
    walkerTrials.emplace_back();
    it = out.walkers.end() - 1;
  }
  auto& seen = walkerTrials[static_cast<std::size_t>(it - out.walkers.begin())];
  if (seen.insert(source).second) ++it->trials;
  ++it->strides;
}

// Evenly thinned so the page stays light.
Eigen::MatrixXd cjThinned(const std::vector<Eigen::RowVectorXd>& points, int most) {
  const int keep = std::min<int>(static_cast<int>(points.size()), most);
  Eigen::MatrixXd out(keep, points.empty() ? 0 : points.front().size());
  for (int i = 0; i < keep; ++i) out.row(i) = points[static_cast<size_t>(i) * points.size() / keep];
  return out;
}

// The stride's manifold, synchronisation and linear normalisation; why not, when one fails ("" when all do).
std::string cjAlignStride(const Stride& s, const Eigen::MatrixXd& y, int n, StrideManifold& g, Synchroniser& sync,
                          LinearTimeNormaliser& lin) {
  if (s.postures.cols() != n) return "posture dimension " + std::to_string(s.postures.cols()) + ", expected " + std::to_string(n);
  if (g.compute(y, s.valid).info() != StrideManifold::Status::Ok) return manifoldReason(g.info());
  if (sync.compute(g.spline()).info() != Synchroniser::Status::Ok) return syncReason(sync.info());
  if (lin.compute(y, s.valid).info() != LinearTimeNormaliser::Status::Ok) return "linear time normalisation failed";
  return {};
}

Aligned alignPerformer(const ActionModel& model, const ASpace& space, const PerformerStrides& in,
                       report::Performer& out, const ComparisonOptions& options, ClinicalAccumulator& clinical) {
  const bool withClinical = !in.clinical.empty() && in.clinical.size() == in.strides.size();
  Aligned al;
  Synchroniser::Options sync_options;
  sync_options.timingWeight = options.timingWeight;
  Synchroniser sync(model.synchronisationReference(), sync_options);
  StrideManifold g;
  LinearTimeNormaliser lin;
  const int n = model.dimension();
  std::vector<Eigen::RowVectorXd> points;
  std::map<std::string, int> trialOf;  // the stride's file is its trial
  std::map<std::string, std::string> clusterOf = cjWalkerOfSource(in, out);
  std::map<std::string, int> unitOf;
  std::vector<std::set<std::string>> walkerTrials;  // per out.walkers entry
  for (std::size_t i = 0; i < in.strides.size(); ++i) {
    const Stride& s = in.strides[i];
    const Eigen::MatrixXd y = s.postures.cols() == n ? space.projectRows(s.postures) : Eigen::MatrixXd();
    const std::string problem = cjAlignStride(s, y, n, g, sync, lin);
    if (!problem.empty()) {
      out.skipped.push_back({s.source + " stride " + std::to_string(i), problem});
      continue;
    }
    const int trial = trialOf.emplace(s.source, static_cast<int>(trialOf.size())).first->second;
    const int unit = out.unit == "walker" ? unitOf.emplace(clusterOf[s.source], static_cast<int>(unitOf.size())).first->second : trial;
    if (withClinical) clinical.add(in.clinical[i], sync, unit);
    cjCountWalker(in, i, out, walkerTrials);
    al.syncY.push_back(sync.samples());
    al.syncX.push_back(space.backProjectRows(sync.samples()));
    al.linearY.push_back(lin.samples());
    al.linearX.push_back(space.backProjectRows(lin.samples()));
    al.used.push_back(s);
    al.trials.push_back(trial);
    al.units.push_back(unit);
    for (int f = 0; f < y.rows(); ++f)
      if (s.isValid(f)) points.push_back(y.row(f).head(std::min<int>(3, static_cast<int>(y.cols()))));
  }
  al.projections = cjThinned(points, options.maxPlottedPostures);
  return al;
}

// Eqs. 16-17: the performer's own mean manifold, key-frames and p-action in the model's aSpace,
// then that closed curve synchronised to the model's key-frames (Section 7).
void ownPAction(const ActionModel& model, const ASpace& space, const std::vector<Stride>& strides,
                report::Performer& out, double timingWeight) {
  ActionModelTrainer::Options o;
  o.fixedSpace = space;
  o.keyFrames = model.keyFrameRule;
  o.keyFrames.minKeyFrames = 2;
  o.variant = model.variant;
  ActionModelTrainer trainer(o);
  trainer.compute(strides);
  if (trainer.info() != ActionModelTrainer::Status::Ok) {
    out.ownPActionNote = "not built: " + trainer.message();
    return;
  }
  const PAction f = trainer.model().pAction();
  if (f.info() != PAction::Status::Ok) {
    out.ownPActionNote = "not built: p-action through " + std::to_string(trainer.model().keyFrameCount()) + " key-frames failed";
    return;
  }
  Synchroniser::Options sync_options;
  sync_options.timingWeight = timingWeight;
  Synchroniser sync(model.synchronisationReference(), sync_options);
  if (sync.compute(f.curve()).info() != Synchroniser::Status::Ok) {
    out.ownPActionNote = std::string("not synchronised: ") + syncReason(sync.info());
    return;
  }
  out.ownPAction = sync.samples();
  out.ownPActionPosture = space.backProjectRows(sync.samples());
  out.ownPActionNote = std::to_string(trainer.model().keyFrameCount()) + " own key-frames, synchronised to the model's " +
                       std::to_string(model.keyFrameCount());
}

// % of gait cycle of synchronised sample s = i / U: piecewise linear through (s_k, % of key-frame k).
Eigen::VectorXd phasePercent(const ActionModel& model, int U) {
  const int K = model.keyFrameCount();
  std::vector<double> s(K + 1), pct(K + 1);
  for (int k = 0; k < K; ++k) {
    s[k] = model.keyFrames[k].arc;
    pct[k] = model.keyFrames[k].gaitCyclePercent;
    if (k > 0) while (pct[k] <= pct[k - 1]) pct[k] += 100.0;  // unroll the circular means
  }
  s[K] = 1.0;
  pct[K] = pct[0] + 100.0;
  Eigen::VectorXd out(U);
  for (int i = 0; i < U; ++i) {
    const double si = double(i) / U;
    int k = 0;
    while (k + 1 < K && si >= s[k + 1]) ++k;
    const double span = s[k + 1] - s[k];
    double v = pct[k] + (span > 0 ? (si - s[k]) / span : 0.0) * (pct[k + 1] - pct[k]);
    v = std::fmod(v, 100.0);
    out(i) = v < 0 ? v + 100.0 : v;
  }
  return out;
}

StrideComparison::Options comparisonOptions(const std::vector<std::string>& names, double alpha, bool intervals = true) {
  StrideComparison::Options o;
  o.alpha = alpha;
  // The alignment baselines report only their mean share significant: no intervals, and 500 relabellings
  // (a third of the compare's time went to their permutations at 2000).
  if (!intervals) {
    o.bootstrap = 0;
    o.permutations = 500;
  }
  for (const auto& name : names) {
    o.angular.push_back(name != "u");
    o.limbs.push_back(name.substr(0, name.find('.')));
  }
  return o;
}

double meanShare(const StrideComparison& c) {
  double share = 0.0;
  for (const auto& d : c.dimensions()) share += d.significantShare;
  return c.dimensions().empty() ? 0.0 : share / c.dimensions().size();
}

// One synchronised curve (U samples at s = i / U, cyclic) resampled on 0, 1, ..., 100 % of the cycle.
Eigen::MatrixXd onPercentGrid(const Eigen::MatrixXd& curve, const GaitCycleMap& map) {
  const Eigen::Index U = curve.rows();
  Eigen::MatrixXd out(101, curve.cols());
  for (int i = 0; i <= 100; ++i) {
    const double x = map.phaseOf(i) * static_cast<double>(U);
    const auto k = static_cast<Eigen::Index>(std::floor(x)) % U;
    const double w = x - std::floor(x);
    out.row(i) = (1.0 - w) * curve.row(k) + w * curve.row((k + 1) % U);
  }
  return out;
}

std::string skippedSummary(const report::Performer& p) {
  if (p.skipped.empty()) return "";
  return " (" + std::to_string(p.skipped.size()) + " left out; first: " + p.skipped.front().file + ": " + p.skipped.front().reason + ")";
}

// The model's dimension names, or u, x1, x2, ... when it carries none that fit.
std::vector<std::string> cjDimensionNames(const ActionModel& model) {
  std::vector<std::string> names = model.dimensionNames;
  if (static_cast<int>(names.size()) != model.dimension()) {
    names.clear();
    for (int i = 0; i < model.dimension(); ++i) names.push_back(i == 0 ? "u" : "x" + std::to_string(i));
  }
  return names;
}

// What the result says of the model: aSpace, key-frames, mean manifold, its p-action at U arcs.
void cjDescribeModel(const ActionModel& model, const ASpace& space, int U, report::ComparisonResult& r) {
  r.variant = model.variant;
  r.m = model.m;
  r.explainedVariance = space.explainedVariance();
  for (const auto& k : model.keyFrames) {
    r.keyFramePhasePercent.push_back(k.gaitCyclePercent);
    r.keyFrameArcs.push_back(k.arc);
    r.keyFrameManifoldP.push_back(k.p);
    r.keyFrameMahalanobis.push_back(space.whitenedDistance(k.coords));
  }
  r.mahalanobisProfile = model.mahalanobisProfile;
  r.modelStability = model.stability;
  r.meanManifold = model.meanManifold;
  r.referenceKeyFrames = model.pActionControlPoints();
  const PAction f = model.pAction();
  r.referencePAction.resize(U, model.m);
  if (f.info() == PAction::Status::Ok)
    for (int i = 0; i < U; ++i) {
      Eigen::VectorXd y(model.m);
      f.evaluateAtArc(double(i) / U, y);
      r.referencePAction.row(i) = y.transpose();
    }
  r.phasePercent = phasePercent(model, U);
}

// One performer: its strides synchronised to the model (at least one, else JobError) and its own p-action.
Aligned cjAlignSide(const ActionModel& model, const ASpace& space, const PerformerStrides& in, report::Performer& p,
                    const ComparisonOptions& options, ClinicalAccumulator& clinical) {
  p.label = in.label;
  p.files = in.files;
  p.stridesFound = static_cast<int>(in.strides.size());
  for (const auto& s : in.skipped) p.skipped.push_back({s.file, s.reason});
  Aligned al = alignPerformer(model, space, in, p, options, clinical);
  p.stridesSynchronised = static_cast<int>(al.used.size());
  p.trials = al.trials.empty() ? 0 : *std::max_element(al.trials.begin(), al.trials.end()) + 1;
  p.units = al.units.empty() ? 0 : *std::max_element(al.units.begin(), al.units.end()) + 1;
  p.postureProjections = al.projections;
  // One stride compares (force-plate trials often hold one): no band and no test, said so.
  if (p.stridesSynchronised < 1)
    throw JobError("performer " + p.label + ": " + std::to_string(p.stridesSynchronised) + " of " +
                   std::to_string(p.stridesFound) + " strides synchronise to the model, expected at least 1" +
                   skippedSummary(p));
  if (p.stridesSynchronised < 2)
    p.ownPActionNote = "not built: one synchronised stride (the stride itself is the performer's curve)";
  else
    ownPAction(model, space, al.used, p, options.timingWeight);
  return al;
}

// Key-frame synchronisation: the main result (the inference's reason names the performers).
void cjMainComparison(const Aligned (&al)[2], const std::vector<std::string>& names, double alpha,
                      report::ComparisonResult& r) {
  StrideComparison::Options mainOptions = comparisonOptions(names, alpha);
  mainOptions.unitA = r.a.unit;
  mainOptions.unitB = r.b.unit;
  StrideComparison main(mainOptions);
  if (main.compute(al[0].syncX, al[1].syncX, names, al[0].units, al[1].units).info() != StrideComparison::Status::Ok)
    throw JobError("comparison failed on the synchronised curves (non-finite values or shape mismatch)");
  r.dimensions = main.dimensions();
  r.ranking = main.limbRanking();
  r.rankingByOffset = main.limbRankingByOffset();
  r.rankingByShape = main.limbRankingByShape();
  r.inference = main.inference();
  if (!r.inference.computed) {
    std::string& why = r.inference.reason;
    const auto at = why.find("A has ");
    if (at != std::string::npos) why.replace(at, 2, r.a.label + " ");
    const auto bt = why.find(", B ");
    if (bt != std::string::npos) why.replace(bt, 4, ", " + r.b.label + " ");
  }
}

// Means and SDs on 0..100 % of the cycle (101 samples), each stride resampled there first.
std::vector<report::PercentCurves> cjPercentCurves(const ActionModel& model, const Aligned (&al)[2],
                                                   const std::vector<std::string>& names, double alpha) {
  const GaitCycleMap map(model);
  std::vector<Eigen::MatrixXd> pctCurves[2];
  for (int side = 0; side < 2; ++side)
    for (const auto& c : al[side].syncX) pctCurves[side].push_back(onPercentGrid(c, map));
  StrideComparison::Options o = comparisonOptions(names, alpha);
  o.minTrials = std::numeric_limits<int>::max();  // means and SDs only
  StrideComparison pct(o);
  std::vector<report::PercentCurves> out;
  if (pct.compute(pctCurves[0], pctCurves[1], names).info() == StrideComparison::Status::Ok)
    for (const auto& d : pct.dimensions()) out.push_back({d.meanA, d.sdA, d.meanB, d.sdB});
  return out;
}

// One alignment baseline: the spread left (aSpace) and the share significant (posture space).
report::Alignment cjAlignment(const std::string& method, const std::vector<Eigen::MatrixXd>& yA,
                              const std::vector<Eigen::MatrixXd>& yB, const std::vector<Eigen::MatrixXd>& xA,
                              const std::vector<Eigen::MatrixXd>& xB, const std::vector<std::string>& names,
                              double alpha, const Aligned (&al)[2]) {
  report::Alignment out;
  out.method = method;
  // A single stride leaves no spread to measure.
  CurveBand bandA, bandB;
  out.residualVarianceA = bandA.compute(yA).info() == CurveBand::Status::Ok ? bandA.residualVariance() : std::nan("");
  out.residualVarianceB = bandB.compute(yB).info() == CurveBand::Status::Ok ? bandB.residualVariance() : std::nan("");
  StrideComparison c(comparisonOptions(names, alpha, false));
  if (c.compute(xA, xB, names, al[0].units, al[1].units).info() == StrideComparison::Status::Ok) {
    out.meanSignificantShare = meanShare(c);
    out.ranking = c.limbRanking();
    out.inference = c.inference().computed;
  }
  return out;
}

// DTW of each linearly normalised stride (whitened aSpace cost) against the pooled mean stride.
void cjDtwAligned(const Aligned (&al)[2], const ASpace& space, double band, std::vector<Eigen::MatrixXd> (&dtwY)[2],
                  std::vector<Eigen::MatrixXd> (&dtwX)[2]) {
  std::vector<Eigen::MatrixXd> pooled(al[0].linearY);
  pooled.insert(pooled.end(), al[1].linearY.begin(), al[1].linearY.end());
  CurveBand meanStride;
  meanStride.compute(pooled);
  DtwAligner dtw({band});
  for (int side = 0; side < 2; ++side)
    for (const auto& c : al[side].linearY) {
      dtw.compute(meanStride.mean(), c, space.inverseEigenvalues());
      dtwY[side].push_back(dtw.aligned());
      dtwX[side].push_back(space.backProjectRows(dtw.aligned()));
    }
}

}  // namespace

report::ComparisonResult compareStrides(const ActionModel& model, const PerformerStrides& a, const PerformerStrides& b,
                                        const ComparisonOptions& options, const Progress& progress) {
  if (model.keyFrameCount() < 2 || model.m <= 0) throw JobError("model has no usable key-frames / aSpace");
  const ASpace space = model.aspace();
  const std::vector<std::string> names = cjDimensionNames(model);
  report::ComparisonResult r;
  r.modelPath = options.modelPath;
  cjDescribeModel(model, space, 100, r);
  r.dimensionNames = names;
  r.alpha = options.alpha;

  Aligned al[2];
  ClinicalAccumulator clinical[2] = {ClinicalAccumulator(model), ClinicalAccumulator(model)};
  const PerformerStrides* in[2] = {&a, &b};
  report::Performer* out[2] = {&r.a, &r.b};
  for (int side = 0; side < 2; ++side) {
    if (progress) progress("synchronise", side, 2, in[side]->label);
    al[side] = cjAlignSide(model, space, *in[side], *out[side], options, clinical[side]);
  }
  if (progress) progress("compare", 0, 3, "");
  cjMainComparison(al, names, options.alpha, r);
  r.percentCurves = cjPercentCurves(model, al, names, options.alpha);
  // Clinical angles over the same synchronised cycle (a separate block of the result).
  if (a.clinical.empty() || b.clinical.empty()) {
    r.clinical.note = "no clinical angles were computed for these strides";
    r.clinical.alpha = options.alpha;
  } else {
    r.clinical = compareClinical(clinical[0], clinical[1], options.alpha);
  }
  r.alignments.push_back(cjAlignment("keyframe", al[0].syncY, al[1].syncY, al[0].syncX, al[1].syncX, names, options.alpha, al));
  if (progress) progress("compare", 1, 3, "linear");
  r.alignments.push_back(cjAlignment("linear", al[0].linearY, al[1].linearY, al[0].linearX, al[1].linearX, names, options.alpha, al));
  if (progress) progress("compare", 2, 3, "dtw");
  std::vector<Eigen::MatrixXd> dtwY[2], dtwX[2];
  cjDtwAligned(al, space, options.dtwBand, dtwY, dtwX);
  r.alignments.push_back(cjAlignment("dtw", dtwY[0], dtwY[1], dtwX[0], dtwX[1], names, options.alpha, al));
  if (progress) progress("compare", 3, 3, "");
  return r;
}

report::ComparisonResult compareWalkers(const ActionModel& model, const std::vector<std::string>& filesA,
                                        const std::vector<std::string>& filesB, const ComparisonLabels& labels,
                                        const std::string& outDir, const ComparisonOptions& options,
                                        const Progress& progress) {
  if (filesA.empty() || filesB.empty()) throw JobError("each performer needs at least one trial (--a and --b)");
  TrialOptions to;
  to.markerSet = options.markerSet;
  to.rateHz = options.rateHz;
  to.subject = options.subject;
  to.clinical = true;
  to.walkers = options.walkers;
  PerformerStrides side[2];
  const std::vector<std::string>* files[2] = {&filesA, &filesB};
  auto collect = [&](const ActionModel& m) {
    const auto known = analysis::BodyModel::variantFromName(m.variant);
    if (!known) throw JobError("model variant '" + m.variant + "' unknown; expected full-body-37 or lower-body-16");
    PostureVariant variant = *known;
    bool enough = true;
    for (int s = 0; s < 2; ++s) {
      TrialStrides t = collectStrides(*files[s], to, progress, &variant);
      side[s].label = s == 0 ? labels.a : labels.b;
      side[s].files = *files[s];
      side[s].strides = std::move(t.strides);
      side[s].skipped = std::move(t.skipped);
      side[s].clinical = std::move(t.clinical);
      side[s].walkers = std::move(t.walkers);
      side[s].walkerSources = std::move(t.walkerSources);
      enough = enough && !side[s].strides.empty();  // one stride a side compares (descriptively)
    }
    return enough;
  };
  // The model's variant; when a side's trials give no stride in it and the model carries its
  // lower-body twin (recordings without arm or head markers), the twin.
  const ActionModel* used = &model;
  if (!collect(model) && model.variant != variantTag(PostureVariant::LowerBody))
    if (const ActionModel* twin = model.withVariant(variantTag(PostureVariant::LowerBody))) {
      used = twin;
      collect(*twin);
    }
  report::ComparisonResult r = compareStrides(*used, side[0], side[1], options, progress);
  if (!outDir.empty()) report::ReportWriter::write(r, outDir);
  return r;
}

}  // namespace aspace::cli
