#include "aspace/analysis/StrideComparison.h"

#include "aspace/analysis/AngleUnits.h"
#include <algorithm>
#include <cmath>
#include <map>

#include "aspace/analysis/CurvePermutationTest.h"
#include "aspace/analysis/CurveStatistics.h"
#include "aspace/analysis/TrialBootstrap.h"

namespace aspace::analysis {
namespace {

// Mean and sample SD of curves of one shape; false when not finite.
bool meanSd(const std::vector<Eigen::MatrixXd>& curves, Eigen::MatrixXd& mean, Eigen::MatrixXd& sd) {
  for (const auto& c : curves)
    if (!c.allFinite()) return false;
  curveMeanSd(curves, mean, sd);
  return true;
}

// Curves grouped by trial: each trial's mean curve (scaled to output units) and stride count.
void trialMeans(const std::vector<Eigen::MatrixXd>& curves, const std::vector<int>& trials, const Eigen::RowVectorXd& scale,
                std::vector<Eigen::MatrixXd>& means, std::vector<int>& counts) {
  std::map<int, std::size_t> slot;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const int key = trials.empty() ? static_cast<int>(i) : trials[i];
    auto it = slot.find(key);
    if (it == slot.end()) {
      it = slot.emplace(key, means.size()).first;
      means.push_back(Eigen::MatrixXd::Zero(curves[i].rows(), curves[i].cols()));
      counts.push_back(0);
    }
    means[it->second] += curves[i];
    ++counts[it->second];
  }
  for (std::size_t j = 0; j < means.size(); ++j)
    means[j] = (means[j] / static_cast<double>(counts[j])).array().rowwise() * scale.array();
}

using ScOptions = StrideComparison::Options;

// NamesMismatch when names, angular flags, limbs or trial labels do not match the curves' layout.
bool scLabelsMatch(Eigen::Index n, const ScOptions& o, const std::vector<std::string>& names,
                   std::size_t strideCountA, const std::vector<int>& trialsA, std::size_t strideCountB,
                   const std::vector<int>& trialsB) {
  return static_cast<Eigen::Index>(names.size()) == n &&
         (o.angular.empty() || static_cast<Eigen::Index>(o.angular.size()) == n) &&
         (o.limbs.empty() || static_cast<Eigen::Index>(o.limbs.size()) == n) &&
         (trialsA.empty() || trialsA.size() == strideCountA) && (trialsB.empty() || trialsB.size() == strideCountB);
}

// The inference over trial means (the units): the permutation test and, when asked, the bootstrap;
// descriptive only, with the reason, when a side has too few units or the test fails.
void scInfer(const ScOptions& o, const std::vector<Eigen::MatrixXd>& unitsA, const std::vector<int>& countA,
             const std::vector<Eigen::MatrixXd>& unitsB, const std::vector<int>& countB, CurvePermutationTest& test,
             TrialBootstrap& boot, StrideComparison::Inference& inf) {
  if (inf.trialsA < o.minTrials || inf.trialsB < o.minTrials) {
    const std::string& ua = o.unitA;
    const std::string& ub = o.unitB;
    const std::string plural = ua == ub ? ua + "s" : "units", single = ua == ub ? ua : "unit";
    inf.reason = "descriptive only: A has " + std::to_string(inf.trialsA) + " " + ua + "(s), B " + std::to_string(inf.trialsB) +
                 " " + ub + "(s); inference (permutation over " + plural + ", " + single + " bootstrap) needs at least " +
                 std::to_string(o.minTrials) + " " + plural + " per performer" + (inf.bands ? "" : "; one stride on a side: no SD band");
  } else if (test.compute(unitsA, unitsB).info() != CurvePermutationTest::Status::Ok) {
    inf.reason = "descriptive only: the permutation test failed on the trial means";
  } else {
    inf.computed = true;
    inf.permutations = test.permutations();
    inf.exhaustive = test.exhaustive();
    inf.smallestP = 1.0 / test.permutations();
    inf.overallThreshold = test.overallThreshold();
    inf.overallPValue = test.overallPValue();
    if (o.bootstrap > 1 && boot.compute(unitsA, countA, unitsB, countB).info() == TrialBootstrap::Status::Ok)
      inf.bootstrapResamples = o.bootstrap;
  }
}

// The inference's per-dimension part: statistic, threshold, p, significant samples, bootstrap intervals.
void scDimensionInference(Eigen::Index d, const StrideComparison::Inference& inf, const CurvePermutationTest& test,
                          const TrialBootstrap& boot, StrideComparison::Dimension& out) {
  out.t = test.t().col(d);
  out.threshold = test.threshold()(d);
  out.pValue = test.pValue()(d);
  out.significant = out.t.array().abs() > out.threshold;
  if (inf.bootstrapResamples > 0) {
    out.offsetInterval = {boot.offsetLow()(d), boot.offsetHigh()(d)};
    out.shapeInterval = {boot.shapeLow()(d), boot.shapeHigh()(d)};
    out.rmsInterval = {boot.rmsLow()(d), boot.rmsHigh()(d)};
    out.differenceLow = boot.differenceLow().col(d);
    out.differenceHigh = boot.differenceHigh().col(d);
  }
}

// One dimension's descriptive figures (in output units): means, SDs, difference and its parts.
void scDescribeDimension(const Eigen::VectorXd& meanA, const Eigen::VectorXd& sdA, const Eigen::VectorXd& meanB,
                         const Eigen::VectorXd& sdB, double scale, StrideComparison::Dimension& out) {
  const Eigen::Index U = meanA.size();
  out.meanA = meanA * scale;
  out.meanB = meanB * scale;
  out.sdA = sdA * scale;
  out.sdB = sdB * scale;
  out.difference = out.meanA - out.meanB;
  const TrialBootstrap::Effect e = TrialBootstrap::effect(out.difference);
  out.rmsDifference = e.rms;
  out.offset = e.offset;
  out.shapeRms = e.shapeRms;
  Eigen::Index arg;
  out.maxAbsDifference = out.difference.cwiseAbs().maxCoeff(&arg);
  out.maxDifferenceSample = static_cast<int>(arg);
  out.maxDifferencePhase = double(arg) / double(U);
  out.rangeA = out.meanA.maxCoeff() - out.meanA.minCoeff();
  out.rangeB = out.meanB.maxCoeff() - out.meanB.minCoeff();
  out.significant = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(U, false);
}

// Limbs in first-seen order, each the RMS over its dimensions (share: the mean).
std::vector<StrideComparison::Limb> scLimbs(const std::vector<StrideComparison::Dimension>& dimensions) {
  struct Acc { double rms2 = 0, off2 = 0, shape2 = 0, share = 0; int count = 0; };
  std::map<std::string, Acc> limbs;
  std::vector<std::string> order;
  for (const StrideComparison::Dimension& d : dimensions) {
    if (!limbs.count(d.limb)) order.push_back(d.limb);
    Acc& acc = limbs[d.limb];
    acc.rms2 += d.rmsDifference * d.rmsDifference;
    acc.off2 += d.offset * d.offset;
    acc.shape2 += d.shapeRms * d.shapeRms;
    acc.share += d.significantShare;
    acc.count += 1;
  }
  std::vector<StrideComparison::Limb> out;
  for (const std::string& name : order) {
    const Acc& a = limbs[name];
    out.push_back({name, std::sqrt(a.rms2 / a.count), std::sqrt(a.off2 / a.count), std::sqrt(a.shape2 / a.count),
                   a.share / a.count});
  }
  return out;
}

}  // namespace

StrideComparison& StrideComparison::compute(const std::vector<Eigen::MatrixXd>& curvesA,
                                            const std::vector<Eigen::MatrixXd>& curvesB,
                                            const std::vector<std::string>& names, const std::vector<int>& trialsA,
                                            const std::vector<int>& trialsB) {
  dimensions_.clear();
  ranking_.clear();
  byOffset_.clear();
  byShape_.clear();
  inference_ = Inference{};
  if (curvesA.empty() || curvesB.empty()) {
    status_ = Status::TooFewStrides;
    return *this;
  }
  const Eigen::Index U = curvesA[0].rows(), n = curvesA[0].cols();
  for (const auto* set : {&curvesA, &curvesB})
    for (const auto& c : *set)
      if (c.rows() != U || c.cols() != n || U == 0) {
        status_ = Status::ShapeMismatch;
        return *this;
      }
  if (!scLabelsMatch(n, options_, names, curvesA.size(), trialsA, curvesB.size(), trialsB)) {
    status_ = Status::NamesMismatch;
    return *this;
  }
  Eigen::MatrixXd meanA, sdA, meanB, sdB;
  if (!meanSd(curvesA, meanA, sdA) || !meanSd(curvesB, meanB, sdB)) {
    status_ = Status::NonFinite;
    return *this;
  }
  Eigen::RowVectorXd scale(n);
  for (Eigen::Index d = 0; d < n; ++d) scale(d) = options_.angular.empty() || options_.angular[d] ? kDegreesPerRadian : 1.0;

  // The design: trials are the units of inference.
  std::vector<Eigen::MatrixXd> unitsA, unitsB;
  std::vector<int> countA, countB;
  trialMeans(curvesA, trialsA, scale, unitsA, countA);
  trialMeans(curvesB, trialsB, scale, unitsB, countB);
  Inference& inf = inference_;
  inf.trialsA = static_cast<int>(unitsA.size());
  inf.trialsB = static_cast<int>(unitsB.size());
  inf.stridesA = static_cast<int>(curvesA.size());
  inf.stridesB = static_cast<int>(curvesB.size());
  inf.bands = curvesA.size() >= 2 && curvesB.size() >= 2;
  CurvePermutationTest test({options_.alpha, options_.permutations, options_.seed});
  TrialBootstrap boot({options_.bootstrap, 1.0 - options_.alpha, options_.seed});
  scInfer(options_, unitsA, countA, unitsB, countB, test, boot, inf);

  dimensions_.resize(n);
  for (Eigen::Index d = 0; d < n; ++d) {
    Dimension& out = dimensions_[d];
    out.name = names[d];
    out.limb = options_.limbs.empty() ? names[d] : options_.limbs[d];
    out.angular = options_.angular.empty() || options_.angular[d];
    scDescribeDimension(meanA.col(d), sdA.col(d), meanB.col(d), sdB.col(d), scale(d), out);
    if (inf.computed) scDimensionInference(d, inf, test, boot, out);
    out.significantShare = out.significant.cast<double>().mean();
  }
  ranking_ = scLimbs(dimensions_);
  byOffset_ = ranking_;
  byShape_ = ranking_;
  std::stable_sort(ranking_.begin(), ranking_.end(),
                   [](const Limb& a, const Limb& b) { return a.rmsDifference > b.rmsDifference; });
  std::stable_sort(byOffset_.begin(), byOffset_.end(), [](const Limb& a, const Limb& b) { return a.offset > b.offset; });
  std::stable_sort(byShape_.begin(), byShape_.end(), [](const Limb& a, const Limb& b) { return a.shapeRms > b.shapeRms; });
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
