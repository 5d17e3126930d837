#include "aspace/analysis/Synchroniser.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace aspace::analysis {

namespace {

// A usable reference: at least two key-frames at increasing arcs in [0, 1) starting at 0, positive
// weights, finite values (and phases when timing is weighted).
bool synReferenceUsable(const Synchroniser::Reference& r, const Synchroniser::Options& o) {
  const Eigen::Index K = r.keyFrames.rows(), m = r.keyFrames.cols();
  bool ok = K >= 2 && r.arcs.size() == K && r.weights.size() == m && r.arcs(0) == 0.0 && r.keyFrames.allFinite() &&
            (r.weights.array() > 0.0).all();
  if (o.timingWeight != 0.0) ok = ok && o.timingWeight > 0.0 && r.phases.size() == K && r.phases.allFinite();
  for (Eigen::Index k = 1; ok && k < K; ++k) ok = r.arcs(k) > r.arcs(k - 1) && r.arcs(k) < 1.0;
  return ok;
}

// Cost of matching curve sample i (φ = i / S) to key-frame k: weighted squared distance, plus the
// timing term (circular phase distance) when weighted.
Eigen::MatrixXd synMatchCosts(const CubicSpline& curve, const Synchroniser::Reference& r, const Synchroniser::Options& o,
                              int S) {
  const Eigen::Index K = r.keyFrames.rows();
  Eigen::MatrixXd cost(S, K);
  Eigen::VectorXd y(r.keyFrames.cols());
  const double period = curve.end() - curve.start();
  for (int i = 0; i < S; ++i) {
    curve.evaluate(curve.start() + period * i / S, y);
    for (Eigen::Index k = 0; k < K; ++k) {
      cost(i, k) = ((y.transpose() - r.keyFrames.row(k)).array().square() * r.weights.transpose().array()).sum();
      if (o.timingWeight > 0.0) {
        double gap = std::abs(static_cast<double>(i) / S - r.phases(k));
        gap -= std::floor(gap);
        gap = std::min(gap, 1.0 - gap);
        cost(i, k) += o.timingWeight * gap * gap;
      }
    }
  }
  return cost;
}

// The cheapest cyclic monotone alignment: each key-frame's sample in the unrolled cycle.
struct SynAlignment {
  double cost = std::numeric_limits<double>::infinity();
  std::vector<int> samples;
};

// Key-frame 0 at sample i0, the others strictly after it within one cycle, consecutive ones at least
// `gap` samples apart. For each start, DP with a running prefix minimum: O(S² K) in total.
SynAlignment synAlign(const Eigen::MatrixXd& cost, int gap) {
  const int S = static_cast<int>(cost.rows());
  const Eigen::Index K = cost.cols();
  const double inf = std::numeric_limits<double>::infinity();
  SynAlignment best;
  best.samples.resize(K);
  Eigen::MatrixXd D(S, K);
  Eigen::MatrixXi from(S, K);
  for (int i0 = 0; i0 < S; ++i0) {
    D.setConstant(inf);
    D(0, 0) = cost(i0, 0);
    for (Eigen::Index k = 1; k < K; ++k) {
      double runMin = inf;
      int runArg = -1;
      for (int j = gap; j < S; ++j) {  // j: offset from i0 in the unrolled cycle
        if (D(j - gap, k - 1) < runMin) { runMin = D(j - gap, k - 1); runArg = j - gap; }
        if (runArg >= 0) {
          D(j, k) = runMin + cost((i0 + j) % S, k);
          from(j, k) = runArg;
        }
      }
    }
    for (int j = gap; j <= S - gap; ++j)  // the wrap back to key-frame 0 keeps the gap too
      if (D(j, K - 1) < best.cost) {
        best.cost = D(j, K - 1);
        int jj = j;
        for (Eigen::Index k = K - 1; k >= 1; --k) { best.samples[k] = i0 + jj; jj = from(jj, k); }
        best.samples[0] = i0;
      }
  }
  return best;
}

// Sub-sample refinement: parabola through the costs around each match, kept monotone. Phases in the
// unrolled cycle (before the whole-cycle shift).
Eigen::VectorXd synRefine(const Eigen::MatrixXd& cost, const std::vector<int>& samples) {
  const int S = static_cast<int>(cost.rows());
  const Eigen::Index K = cost.cols();
  Eigen::VectorXd unrolled(K);
  for (Eigen::Index k = 0; k < K; ++k) {
    const int j = samples[k];
    const double a = cost(((j - 1) % S + S) % S, k), b = cost(j % S, k), c = cost((j + 1) % S, k);
    const double denom = a - 2.0 * b + c;
    // Clamped below half a sample so that refined matches stay strictly ordered.
    const double offset = denom > 0.0 ? std::clamp(0.5 * (a - c) / denom, -0.45, 0.45) : 0.0;
    unrolled(k) = (j + offset) / S;
  }
  return unrolled;
}

}  // namespace

Synchroniser::Synchroniser(Reference reference, Options options)
    : reference_(std::move(reference)), options_(options) {}

double Synchroniser::ownArc(double phi) const {
  const double cycles = std::floor(phi);
  const double t = curve_.start() + (phi - cycles) * (curve_.end() - curve_.start());
  return cycles * arc_.totalLength() + arc_.lengthAt(t);
}

double Synchroniser::phaseOfArc(double a) const {
  const double L = arc_.totalLength();
  const double cycles = std::floor(a / L);
  const double t = arc_.parameterAt(a / L - cycles);
  return cycles + (t - curve_.start()) / (curve_.end() - curve_.start());
}

Synchroniser& Synchroniser::compute(const CubicSpline& curve) {
  status_ = Status::NotComputed;
  const Eigen::Index K = reference_.keyFrames.rows(), m = reference_.keyFrames.cols();
  if (!synReferenceUsable(reference_, options_)) {
    status_ = Status::InvalidReference;
    return *this;
  }
  if (curve.info() != CubicSpline::Status::Ok) {
    status_ = Status::InvalidCurve;
    return *this;
  }
  if (curve.dimension() != m) {
    status_ = Status::DimensionMismatch;
    return *this;
  }
  curve_ = curve;
  arc_.compute(curve_);
  if (arc_.info() != ArcLength::Status::Ok) {
    status_ = Status::InvalidCurve;
    return *this;
  }
  const int S = options_.alignmentSamples > 0 ? options_.alignmentSamples
                                              : std::max(4 * curve.knotCount(), 120);
  // Consecutive key-frames at least `gap` samples apart: matches never collapse onto one posture.
  const int gap = std::max(1, static_cast<int>(std::ceil(options_.minSeparation * S)));
  if (S < 2 * K || gap * K > S) {
    status_ = Status::NoCorrespondence;
    return *this;
  }
  const Eigen::MatrixXd cost = synMatchCosts(curve_, reference_, options_, S);
  const SynAlignment best = synAlign(cost, gap);
  if (!std::isfinite(best.cost)) {
    status_ = Status::NoCorrespondence;
    return *this;
  }
  cost_ = best.cost;
  unrolled_ = synRefine(cost, best.samples);
  const double shift = std::floor(unrolled_(0));
  unrolled_.array() -= shift;
  for (Eigen::Index k = 1; k < K; ++k)
    if (!(unrolled_(k) > unrolled_(k - 1)) || !(unrolled_(k) < unrolled_(0) + 1.0)) {
      status_ = Status::NoCorrespondence;
      return *this;
    }
  phases_ = unrolled_.array() - unrolled_.array().floor();
  ownArcs_.resize(K + 1);
  for (Eigen::Index k = 0; k < K; ++k) ownArcs_(k) = ownArc(unrolled_(k));
  ownArcs_(K) = ownArcs_(0) + arc_.totalLength();
  // Resample: reference phase u in segment k maps linearly onto the curve's own arc length.
  const int U = std::max(options_.outputSamples, 1);
  const double period = curve.end() - curve.start();
  Eigen::VectorXd y(m);
  samples_.resize(U, m);
  samplePhases_.resize(U);
  for (int i = 0; i < U; ++i) {
    samplePhases_(i) = inverseWarp(static_cast<double>(i) / U);
    curve_.evaluate(curve.start() + period * samplePhases_(i), y);
    samples_.row(i) = y.transpose();
  }
  status_ = Status::Ok;
  return *this;
}

double Synchroniser::inverseWarp(double u) const {
  const Eigen::Index K = unrolled_.size();
  Eigen::Index k = 0;
  while (k + 1 < K && u >= reference_.arcs(k + 1)) ++k;
  const double s0 = reference_.arcs(k), s1 = k + 1 < K ? reference_.arcs(k + 1) : 1.0;
  const double frac = (u - s0) / (s1 - s0);
  double phi;
  if (ownArcs_(k + 1) - ownArcs_(k) > 1e-12 * arc_.totalLength()) {
    phi = phaseOfArc(ownArcs_(k) + frac * (ownArcs_(k + 1) - ownArcs_(k)));
  } else {  // the curve does not move in this segment: fall back to linear in phase
    const double phiEnd = k + 1 < K ? unrolled_(k + 1) : unrolled_(0) + 1.0;
    phi = unrolled_(k) + frac * (phiEnd - unrolled_(k));
  }
  return phi - std::floor(phi);
}

double Synchroniser::curvePhase(double s) const {
  if (status_ != Status::Ok || !std::isfinite(s)) return std::numeric_limits<double>::quiet_NaN();
  return inverseWarp(s - std::floor(s));
}

double Synchroniser::warp(double phi) const {
  if (status_ != Status::Ok) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index K = unrolled_.size();
  phi -= std::floor(phi);
  if (phi < unrolled_(0)) phi += 1.0;
  Eigen::Index k = 0;
  while (k + 1 < K && phi >= unrolled_(k + 1)) ++k;
  const double s0 = reference_.arcs(k), s1 = k + 1 < K ? reference_.arcs(k + 1) : 1.0;
  const double a0 = ownArcs_(k), a1 = ownArcs_(k + 1);
  double frac;
  if (a1 - a0 > 1e-12 * arc_.totalLength()) {
    frac = (ownArc(phi) - a0) / (a1 - a0);
  } else {
    const double phiEnd = k + 1 < K ? unrolled_(k + 1) : unrolled_(0) + 1.0;
    frac = (phi - unrolled_(k)) / (phiEnd - unrolled_(k));
  }
  const double s = s0 + std::clamp(frac, 0.0, 1.0) * (s1 - s0);
  return s - std::floor(s);
}

Eigen::VectorXd Synchroniser::frameWarp(int frames) const {
  Eigen::VectorXd out(std::max(frames, 0));
  for (int f = 0; f < frames; ++f) out(f) = warp(frames > 1 ? static_cast<double>(f) / (frames - 1) : 0.0);
  return out;
}

}  // namespace aspace::analysis
