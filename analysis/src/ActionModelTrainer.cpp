#include "aspace/analysis/ActionModelTrainer.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "aspace/analysis/MeanManifold.h"
#include "aspace/analysis/StrideManifold.h"

namespace aspace::analysis {

namespace {

using AmtStatus = ActionModelTrainer::Status;

// Why a training step stopped: the status and its message.
struct AmtFailure {
  AmtStatus status;
  std::string message;
};
using AmtStep = std::optional<AmtFailure>;

// Why a stride cannot be used ("" when it can): layout, flags, finite values, enough valid frames,
// valid foot strikes.
std::string amtStrideProblem(const Stride& s, Eigen::Index n) {
  if (s.postures.cols() != n)
    return "posture dimension " + std::to_string(s.postures.cols()) + ", expected " + std::to_string(n);
  if (s.valid.size() != 0 && s.valid.size() != s.postures.rows())
    return "valid flags for " + std::to_string(s.valid.size()) + " frames, expected " + std::to_string(s.postures.rows());
  if (s.validCount() < StrideManifold::kMinValidFrames)
    return std::to_string(s.validCount()) + " valid frames, expected at least " +
           std::to_string(StrideManifold::kMinValidFrames);
  if (!s.isValid(0) || !s.isValid(s.frameCount() - 1)) return "first or last frame (foot strike) invalid";
  for (int f = 0; f < s.frameCount(); ++f)
    if (s.isValid(f) && !s.postures.row(f).allFinite()) return "non-finite posture value in valid frame " + std::to_string(f);
  return {};
}

// 1. The usable strides' indices; the others recorded in model.skipped, the sources in model.files.
std::vector<int> amtScreenStrides(const std::vector<Stride>& strides, Eigen::Index n, ActionModel& model) {
  std::vector<int> used;
  for (size_t i = 0; i < strides.size(); ++i) {
    const Stride& s = strides[i];
    const std::string reason = amtStrideProblem(s, n);
    if (!reason.empty()) {
      model.skipped.push_back({static_cast<int>(i), s.source, reason});
      continue;
    }
    used.push_back(static_cast<int>(i));
    if (std::find(model.files.begin(), model.files.end(), s.source) == model.files.end()) model.files.push_back(s.source);
  }
  model.stridesUsed = static_cast<int>(used.size());
  return used;
}

void amtAggregateHeelPhases(const std::vector<Stride>& strides, const std::vector<int>& used, ActionModel& model) {
  std::vector<double> right, left, right_trough, left_trough;
  for (int i : used) {
    right.push_back(strides[i].right_heel_peak);
    left.push_back(strides[i].left_heel_peak);
    right_trough.push_back(strides[i].right_heel_trough);
    left_trough.push_back(strides[i].left_heel_trough);
  }
  model.rightHeelPeak = StrikePhaseEstimator::aggregate(right);
  model.leftHeelPeak = StrikePhaseEstimator::aggregate(left);
  model.rightHeelTrough = StrikePhaseEstimator::aggregate(right_trough);
  model.leftHeelTrough = StrikePhaseEstimator::aggregate(left_trough);
}

// 2. Ω from the pooled valid postures (or the fixed aSpace the options give).
AmtStep amtFitSpace(const std::vector<Stride>& strides, const std::vector<int>& used, Eigen::Index n,
                    const ActionModelTrainer::Options& options, ActionModel& model, ASpace& aspace) {
  std::vector<const Eigen::MatrixXd*> blocks;
  std::vector<const ASpace::ValidFlags*> flags;
  for (int i : used) {
    blocks.push_back(&strides[i].postures);
    flags.push_back(&strides[i].valid);
  }
  if (options.fixedSpace) {
    aspace = *options.fixedSpace;
    if (aspace.info() != ASpace::Status::Ok || aspace.dimension() != n)
      return AmtFailure{AmtStatus::PcaFailed, "fixed aSpace unusable (dimension " + std::to_string(aspace.dimension()) +
                                                  ", expected " + std::to_string(n) + ")"};
    model.varianceThreshold = aspace.threshold();
  } else {
    aspace.compute(blocks, flags, options.varianceThreshold);
  }
  if (aspace.info() != ASpace::Status::Ok)
    return AmtFailure{AmtStatus::PcaFailed, "PCA failed (no variance or invalid threshold)"};
  model.mean = aspace.mean();
  model.eigenvectors = aspace.eigenvectors();
  model.eigenvalues = aspace.eigenvalues();
  model.m = aspace.m();
  model.postureCount = aspace.postureCount();
  return std::nullopt;
}

// 3. Each stride's manifold and their mean.
AmtStep amtFitManifolds(const std::vector<Stride>& strides, const std::vector<int>& used, const ASpace& aspace,
                        int samples, std::vector<StrideManifold>& manifolds, MeanManifold& mean, ActionModel& model) {
  manifolds.assign(used.size(), StrideManifold());
  for (size_t j = 0; j < used.size(); ++j) {
    const Stride& s = strides[used[j]];
    manifolds[j].compute(aspace.projectRows(s.postures.array().isFinite().select(s.postures, 0.0)), s.valid);
    if (manifolds[j].info() != StrideManifold::Status::Ok)
      return AmtFailure{AmtStatus::ManifoldFailed, s.source + ": stride manifold could not be fitted"};
  }
  mean.compute(manifolds, samples);
  if (mean.info() != MeanManifold::Status::Ok)
    return AmtFailure{AmtStatus::ManifoldFailed, "mean manifold failed (samples " + std::to_string(samples) + ")"};
  model.meanManifold = mean.samples();
  model.mahalanobisProfile = mean.mahalanobisProfile(aspace.eigenvalues());
  return std::nullopt;
}

// 4a. The phases of the detected key-frames the options keep.
AmtStep amtKeptPhases(const KeyFrameDetector& detector, const ActionModelTrainer::Options& options,
                      std::vector<double>& keptPhases) {
  const auto& drop = options.dropKeyFrames;
  for (int k = 0; k < detector.count(); ++k)
    if (std::find(drop.begin(), drop.end(), k) == drop.end())
      keptPhases.push_back(detector.keyFrames()[static_cast<std::size_t>(k)].p);
  for (int d : drop)
    if (d < 0 || d >= detector.count())
      return AmtFailure{AmtStatus::KeyFramesFailed, "key-frame " + std::to_string(d) +
                                                        " to drop, expected an index below the " +
                                                        std::to_string(detector.count()) + " detected"};
  if (static_cast<int>(keptPhases.size()) < options.keyFrames.minKeyFrames)
    return AmtFailure{AmtStatus::KeyFramesFailed, std::to_string(keptPhases.size()) + " key-frames left of " +
                                                      std::to_string(detector.count()) + " detected, expected at least " +
                                                      std::to_string(options.keyFrames.minKeyFrames)};
  return std::nullopt;
}

// 4b. The p-action through the kept key-frames, whose coordinates are the mean manifold at the refined
// phase (linear between samples).
AmtStep amtPAction(const std::vector<double>& keptPhases, int m, int S, ActionModel& model) {
  const int K = static_cast<int>(keptPhases.size());
  Eigen::MatrixXd points(K, m);
  Eigen::VectorXd phases(K);
  for (int k = 0; k < K; ++k) {
    const double p = keptPhases[static_cast<std::size_t>(k)];
    const double x = p * S;
    const int i0 = static_cast<int>(std::floor(x)) % S, i1 = (i0 + 1) % S;
    const double w = x - std::floor(x);
    points.row(k) = (1.0 - w) * model.meanManifold.row(i0) + w * model.meanManifold.row(i1);
    phases(k) = p;
  }
  PAction f;
  f.compute(points, phases);
  if (f.info() != PAction::Status::Ok)
    return AmtFailure{AmtStatus::PActionFailed, "p-action through " + std::to_string(K) + " key-frames failed"};
  model.keyFrames.resize(K);
  for (int k = 0; k < K; ++k) {
    model.keyFrames[k].p = phases(k);
    model.keyFrames[k].arc = f.keyFrameArcs()(k);
    model.keyFrames[k].coords = points.row(k).transpose();
  }
  return std::nullopt;
}

// 5. Each key-frame's position in the gait cycle: circular mean over the synchronised strides.
AmtStep amtGaitCyclePositions(const std::vector<Stride>& strides, const std::vector<int>& used,
                              const std::vector<StrideManifold>& manifolds, ActionModel& model,
                              std::vector<Eigen::VectorXd>& strideKeyPhases) {
  const int K = static_cast<int>(model.keyFrames.size());
  Synchroniser sync(model.synchronisationReference());
  Eigen::MatrixXd sumCos = Eigen::VectorXd::Zero(K), sumSin = Eigen::VectorXd::Zero(K);
  for (size_t j = 0; j < manifolds.size(); ++j) {
    sync.compute(manifolds[j].spline());
    if (sync.info() != Synchroniser::Status::Ok)
      return AmtFailure{AmtStatus::SynchronisationFailed, strides[used[j]].source + ": stride could not be synchronised"};
    strideKeyPhases.push_back(sync.keyFramePhases());
    for (int k = 0; k < K; ++k) {
      sumCos(k) += std::cos(2 * M_PI * sync.keyFramePhases()(k));
      sumSin(k) += std::sin(2 * M_PI * sync.keyFramePhases()(k));
    }
  }
  const double J = static_cast<double>(manifolds.size());
  for (int k = 0; k < K; ++k) {
    double angle = std::atan2(sumSin(k), sumCos(k)) / (2 * M_PI);
    angle -= std::floor(angle);
    const double R = std::min(1.0, std::hypot(sumCos(k), sumSin(k)) / J);
    model.keyFrames[k].gaitCyclePercent = 100.0 * angle;
    model.keyFrames[k].gaitCycleSpreadPercent = 100.0 * std::sqrt(-2.0 * std::log(std::max(R, 1e-300))) / (2 * M_PI);
  }
  return std::nullopt;
}

}  // namespace

ActionModelTrainer::Status ActionModelTrainer::fail(Status s, std::string message) {
  status_ = s;
  message_ = std::move(message);
  return s;
}

ActionModelTrainer& ActionModelTrainer::compute(const std::vector<Stride>& strides) {
  status_ = Status::NotComputed;
  message_.clear();
  model_ = ActionModel();
  strideKeyPhases_.clear();
  detected_.clear();
  model_.variant = options_.variant;
  model_.dimensionNames = options_.dimensionNames;
  model_.varianceThreshold = options_.varianceThreshold;
  model_.keyFrameRule = options_.keyFrames;
  const auto failed = [this](const AmtStep& step) {
    if (step) fail(step->status, step->message);
    return step.has_value();
  };

  const Eigen::Index n = !options_.dimensionNames.empty() ? static_cast<Eigen::Index>(options_.dimensionNames.size())
                         : strides.empty()                ? 0
                                                          : strides.front().postures.cols();
  const std::vector<int> used = amtScreenStrides(strides, n, model_);
  amtAggregateHeelPhases(strides, used, model_);
  if (used.empty()) {
    fail(Status::NoUsableStride, "no usable stride among " + std::to_string(strides.size()) +
                                     (model_.skipped.empty() ? "" : " (first skipped: " + model_.skipped[0].source +
                                                                        ": " + model_.skipped[0].reason + ")"));
    return *this;
  }
  if (used.size() < 2) {
    fail(Status::TooFewStrides, "1 usable stride, expected at least 2");
    return *this;
  }
  ASpace aspace;
  if (failed(amtFitSpace(strides, used, n, options_, model_, aspace))) return *this;
  std::vector<StrideManifold> manifolds;
  MeanManifold mean;
  if (failed(amtFitManifolds(strides, used, aspace, options_.manifoldSamples, manifolds, mean, model_))) return *this;

  // 4. Key-frames and the p-action.
  KeyFrameDetector detector(options_.keyFrames);
  detector.compute(model_.mahalanobisProfile);
  if (detector.info() != KeyFrameDetector::Status::Ok) {
    fail(Status::KeyFramesFailed, std::to_string(detector.count()) + " key-frames found, expected at least " +
                                      std::to_string(options_.keyFrames.minKeyFrames));
    return *this;
  }
  detected_ = detector.keyFrames();
  std::vector<double> keptPhases;
  if (failed(amtKeptPhases(detector, options_, keptPhases))) return *this;
  if (failed(amtPAction(keptPhases, aspace.m(), mean.sampleCount(), model_))) return *this;
  if (failed(amtGaitCyclePositions(strides, used, manifolds, model_, strideKeyPhases_))) return *this;
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
