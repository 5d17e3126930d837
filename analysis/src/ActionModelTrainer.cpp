#include "aspace/analysis/ActionModelTrainer.h"

#include <algorithm>
#include <cmath>

#include "aspace/analysis/MeanManifold.h"
#include "aspace/analysis/StrideManifold.h"

namespace aspace::analysis {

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

  // 1. Screen strides: layout, flags, finite values, enough valid frames, valid foot strikes.
  const Eigen::Index n = !options_.dimensionNames.empty() ? static_cast<Eigen::Index>(options_.dimensionNames.size())
                         : strides.empty()                ? 0
                                                          : strides.front().postures.cols();
  std::vector<int> used;
  for (size_t i = 0; i < strides.size(); ++i) {
    const Stride& s = strides[i];
    std::string reason;
    if (s.postures.cols() != n) {
      reason = "posture dimension " + std::to_string(s.postures.cols()) + ", expected " + std::to_string(n);
    } else if (s.valid.size() != 0 && s.valid.size() != s.postures.rows()) {
      reason = "valid flags for " + std::to_string(s.valid.size()) + " frames, expected " +
               std::to_string(s.postures.rows());
    } else if (s.validCount() < StrideManifold::kMinValidFrames) {
      reason = std::to_string(s.validCount()) + " valid frames, expected at least " +
               std::to_string(StrideManifold::kMinValidFrames);
    } else if (!s.isValid(0) || !s.isValid(s.frameCount() - 1)) {
      reason = "first or last frame (foot strike) invalid";
    } else {
      for (int f = 0; f < s.frameCount() && reason.empty(); ++f)
        if (s.isValid(f) && !s.postures.row(f).allFinite())
          reason = "non-finite posture value in valid frame " + std::to_string(f);
    }
    if (!reason.empty()) {
      model_.skipped.push_back({static_cast<int>(i), s.source, reason});
      continue;
    }
    used.push_back(static_cast<int>(i));
    if (std::find(model_.files.begin(), model_.files.end(), s.source) == model_.files.end())
      model_.files.push_back(s.source);
  }
  model_.stridesUsed = static_cast<int>(used.size());
  {
    std::vector<double> right, left, right_trough, left_trough;
    for (int i : used) {
      right.push_back(strides[i].right_heel_peak);
      left.push_back(strides[i].left_heel_peak);
      right_trough.push_back(strides[i].right_heel_trough);
      left_trough.push_back(strides[i].left_heel_trough);
    }
    model_.rightHeelPeak = StrikePhaseEstimator::aggregate(right);
    model_.leftHeelPeak = StrikePhaseEstimator::aggregate(left);
    model_.rightHeelTrough = StrikePhaseEstimator::aggregate(right_trough);
    model_.leftHeelTrough = StrikePhaseEstimator::aggregate(left_trough);
  }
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

  // 2. Ω from the pooled valid postures.
  std::vector<const Eigen::MatrixXd*> blocks;
  std::vector<const ASpace::ValidFlags*> flags;
  for (int i : used) {
    blocks.push_back(&strides[i].postures);
    flags.push_back(&strides[i].valid);
  }
  ASpace aspace;
  if (options_.fixedSpace) {
    aspace = *options_.fixedSpace;
    if (aspace.info() != ASpace::Status::Ok || aspace.dimension() != n) {
      fail(Status::PcaFailed, "fixed aSpace unusable (dimension " + std::to_string(aspace.dimension()) +
                                  ", expected " + std::to_string(n) + ")");
      return *this;
    }
    model_.varianceThreshold = aspace.threshold();
  } else {
    aspace.compute(blocks, flags, options_.varianceThreshold);
  }
  if (aspace.info() != ASpace::Status::Ok) {
    fail(Status::PcaFailed, "PCA failed (no variance or invalid threshold)");
    return *this;
  }
  model_.mean = aspace.mean();
  model_.eigenvectors = aspace.eigenvectors();
  model_.eigenvalues = aspace.eigenvalues();
  model_.m = aspace.m();
  model_.postureCount = aspace.postureCount();

  // 3. Manifolds and their mean.
  std::vector<StrideManifold> manifolds(used.size());
  for (size_t j = 0; j < used.size(); ++j) {
    const Stride& s = strides[used[j]];
    manifolds[j].compute(aspace.projectRows(s.postures.array().isFinite().select(s.postures, 0.0)), s.valid);
    if (manifolds[j].info() != StrideManifold::Status::Ok) {
      fail(Status::ManifoldFailed, s.source + ": stride manifold could not be fitted");
      return *this;
    }
  }
  MeanManifold mean;
  mean.compute(manifolds, options_.manifoldSamples);
  if (mean.info() != MeanManifold::Status::Ok) {
    fail(Status::ManifoldFailed, "mean manifold failed (samples " + std::to_string(options_.manifoldSamples) + ")");
    return *this;
  }
  model_.meanManifold = mean.samples();
  model_.mahalanobisProfile = mean.mahalanobisProfile(aspace.eigenvalues());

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
  for (int k = 0; k < detector.count(); ++k) {
    const auto& drop = options_.dropKeyFrames;
    if (std::find(drop.begin(), drop.end(), k) == drop.end()) keptPhases.push_back(detected_[static_cast<std::size_t>(k)].p);
  }
  for (int d : options_.dropKeyFrames)
    if (d < 0 || d >= detector.count()) {
      fail(Status::KeyFramesFailed, "key-frame " + std::to_string(d) + " to drop, expected an index below the " +
                                        std::to_string(detector.count()) + " detected");
      return *this;
    }
  if (static_cast<int>(keptPhases.size()) < options_.keyFrames.minKeyFrames) {
    fail(Status::KeyFramesFailed, std::to_string(keptPhases.size()) + " key-frames left of " + std::to_string(detector.count()) +
                                      " detected, expected at least " + std::to_string(options_.keyFrames.minKeyFrames));
    return *this;
  }
  const int K = static_cast<int>(keptPhases.size());
  Eigen::MatrixXd points(K, aspace.m());
  Eigen::VectorXd phases(K);
  // Key-frame coordinates: the mean manifold at the refined phase (linear between samples).
  const int S = mean.sampleCount();
  for (int k = 0; k < K; ++k) {
    const double p = keptPhases[static_cast<std::size_t>(k)];
    const double x = p * S;
    const int i0 = static_cast<int>(std::floor(x)) % S, i1 = (i0 + 1) % S;
    const double w = x - std::floor(x);
    points.row(k) = (1.0 - w) * model_.meanManifold.row(i0) + w * model_.meanManifold.row(i1);
    phases(k) = p;
  }
  PAction f;
  f.compute(points, phases);
  if (f.info() != PAction::Status::Ok) {
    fail(Status::PActionFailed, "p-action through " + std::to_string(K) + " key-frames failed");
    return *this;
  }
  model_.keyFrames.resize(K);
  for (int k = 0; k < K; ++k) {
    model_.keyFrames[k].p = phases(k);
    model_.keyFrames[k].arc = f.keyFrameArcs()(k);
    model_.keyFrames[k].coords = points.row(k).transpose();
  }

  // 5. Each key-frame's position in the gait cycle: circular mean over the synchronised strides.
  Synchroniser sync(model_.synchronisationReference());
  Eigen::MatrixXd sumCos = Eigen::VectorXd::Zero(K), sumSin = Eigen::VectorXd::Zero(K);
  for (size_t j = 0; j < manifolds.size(); ++j) {
    sync.compute(manifolds[j].spline());
    if (sync.info() != Synchroniser::Status::Ok) {
      fail(Status::SynchronisationFailed, strides[used[j]].source + ": stride could not be synchronised");
      return *this;
    }
    strideKeyPhases_.push_back(sync.keyFramePhases());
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
    model_.keyFrames[k].gaitCyclePercent = 100.0 * angle;
    model_.keyFrames[k].gaitCycleSpreadPercent = 100.0 * std::sqrt(-2.0 * std::log(std::max(R, 1e-300))) / (2 * M_PI);
  }
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
