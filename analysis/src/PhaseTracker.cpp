#include "aspace/analysis/PhaseTracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "PhaseBeliefKernels.h"

namespace aspace::analysis {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
double wrap01(double x) { return x - std::floor(x); }

// Scratch memory of an update, shared by every tracker on a thread. An online stage runs thousands
// of trackers in turn; per-tracker scratch would be cold in cache at each frame, shared scratch
// stays hot, so only the belief itself is cold. It only grows (sized by the constructor, which runs
// on the tracker's thread), so an update never allocates.
struct Workspace {
  std::vector<float> single;
  std::vector<double> wide;
};
thread_local Workspace t_workspace;

// The workspace's parts: shifted belief (rows × n), the frame's likelihood (n), column sums (n),
// row sums (rows), in single precision like the belief; n doubles for the likelihood's exponent and
// then an observation's window.
struct Scratch {
  float* shifted;
  float* weight;
  float* colsum;
  float* rowsum;
  double* window;
};
Scratch scratch(int rows, int n) {
  const std::size_t singles = static_cast<std::size_t>(rows) * n + 2 * static_cast<std::size_t>(n) + rows;
  if (t_workspace.single.size() < singles) t_workspace.single.resize(singles);
  if (t_workspace.wide.size() < static_cast<std::size_t>(n)) t_workspace.wide.resize(n);
  Scratch s;
  s.shifted = t_workspace.single.data();
  s.weight = s.shifted + static_cast<std::size_t>(rows) * n;
  s.colsum = s.weight + n;
  s.rowsum = s.colsum + n;
  s.window = t_workspace.wide.data();
  return s;
}
}  // namespace

PhaseTracker::PhaseTracker(const PhaseReference& reference, const PhaseTrackerConfig& config)
    : PhaseTracker(std::make_shared<const PhaseTrackerTables>(reference, config)) {}

PhaseTracker::PhaseTracker(std::shared_ptr<const PhaseTrackerTables> tables)
    : tables_(std::move(tables)), phase_bins_(tables_ ? tables_->phaseBins() : 0) {
  if (!tables_) throw std::invalid_argument("PhaseTracker: no tables");
  belief_.resize(tables_->rows(), phase_bins_);
  scratch(tables_->rows(), phase_bins_);  // sized here, on the tracker's thread: updates never allocate
  distance_.resize(phase_bins_);
  phase_marginal_.resize(phase_bins_);
  reset();
}

void PhaseTracker::reset() {
  belief_.setConstant(static_cast<float>(1.0 / static_cast<double>(belief_.size())));
  belief_scale_ = 1;
  belief_offset_ = 0;
  phase_marginal_.setConstant(1.0 / phase_bins_);
  estimate_ = PhaseEstimate{};
  started_ = false;
  output_offset_ = 0;
  last_time_ = 0;
  monotone_progress_ = 0;
  last_completion_time_ = -1;
  event_count_ = 0;
}

bool PhaseTracker::likelihood(const double* y, float* weight, double* scratch) {
  const PhaseReference& ref = tables_->reference();
  // d_i = Σ_k w_k (y_k − r_ik)², vectorised over the phase bins.
  detail::weightedDistances(ref.samples.data(), ref.weights.data(), y, phase_bins_, ref.dimensions(), distance_.data());
  const double dmin = distance_.minCoeff();
  if (!std::isfinite(dmin)) return false;  // a non-finite posture carries no information
  const double half_scale = 0.5 * tables_->config().likelihood_scale;
  // At least e^-46 ≈ 1e-20: with the belief floor the belief then stays above 1e-28, clear of
  // float's denormals (slow) and of zero; a likelihood ratio of 1e20 is far beyond any real one.
  // The exponent in double, exp in single precision (the belief's; Eigen's float exp is several
  // times cheaper than its double one, and a cast inside the expression would make it scalar).
  Eigen::Map<Eigen::ArrayXd> exponent(scratch, phase_bins_);
  exponent = (-half_scale * (distance_.array() - dmin)).max(-46.0);
  Eigen::Map<Eigen::ArrayXf> w(weight, phase_bins_);
  w = exponent.cast<float>();
  w = w.exp();
  return true;
}

void PhaseTracker::applyObservation(const PhaseObservation& o, double time_s, double* window) {
  if (!std::isfinite(o.phase) || !std::isfinite(o.time_s) || !(o.sd > 0)) return;
  const int n = phase_bins_;
  // Likelihood of the observation: a mixture of a Gaussian density (the event is where it says,
  // SD o.sd) and, with weight `tail`, a uniform density (a false detection).
  const double tail = std::clamp(tables_->config().observation_tail, 1e-6, 1.0);
  const double peak = (1 - tail) / (o.sd * std::sqrt(kTwoPi)) / tail;  // Gaussian peak relative to the tail
  // Only bins within 4 SD get more than the tail; the rest of each row is scaled by the tail alone.
  const int half = std::min((n - 1) / 2, static_cast<int>(std::ceil(4 * o.sd * n)));
  const double inv_sd = 1.0 / o.sd;
  const int width = 2 * half + 1;
  Eigen::Map<Eigen::ArrayXd> gauss(window, width);
  for (int r = 0; r < belief_.rows(); ++r) {
    const double centre = wrap01(o.phase + tables_->frequencies()[r] * (time_s - o.time_s)) * n;
    const int c = static_cast<int>(std::lround(centre));
    // Standardised offsets of the window's bins, then one vectorised exp for the whole window.
    for (int j = 0; j < width; ++j) {
      const double d = (c + j - half - centre) / n * inv_sd;
      gauss[j] = -0.5 * d * d;
    }
    gauss = 1.0 + peak * gauss.exp();
    float* row = belief_.row(r).data();
    belief_.row(r) *= static_cast<float>(tail);
    for (int j = 0; j < width; ++j) {
      int i = c + j - half;
      i = i < 0 ? i + n : (i >= n ? i - n : i);
      row[i] = static_cast<float>(row[i] * gauss[j]);
    }
  }
}

void PhaseTracker::advance(int steps, const double* y, std::span<const PhaseObservation> observations, double time_s) {
  const int n = phase_bins_;
  const int rows = static_cast<int>(belief_.rows());
  const Scratch w = scratch(rows, n);
  const bool weighted = y != nullptr && likelihood(y, w.weight, w.window);
  const float mu = static_cast<float>(std::clamp(tables_->config().frequency_drift, 0.0, 0.25));
  // The belief is kept as scale·raw + offset (the normalisation and floor of the last frame are
  // folded into the next pass over it): prediction is linear and keeps a uniform belief uniform,
  // so it runs on the raw values, and the last pass of the frame applies scale, offset and the
  // likelihood while it writes, summing columns and rows as it goes. One read and one write of the
  // (cold) belief per predicted frame instead of five passes.
  double alpha = belief_scale_, gamma = belief_offset_;
  for (int s = 0; s < steps; ++s) {
    detail::shiftRows(belief_.data(), w.shifted, rows, n, tables_->tapData(), tables_->tapOffsetData());
    const bool last = s + 1 == steps;
    detail::driftRows(w.shifted, belief_.data(), rows, n, mu, last && weighted ? w.weight : nullptr,
                      static_cast<float>(alpha), static_cast<float>(gamma), last ? w.colsum : nullptr,
                      last ? w.rowsum : nullptr);
  }
  if (weighted) {
    if (steps == 0)
      detail::weightRows(belief_.data(), rows, n, w.weight, static_cast<float>(alpha), static_cast<float>(gamma), w.colsum,
                         w.rowsum);
    alpha = 1;
    gamma = 0;
  } else if (steps == 0) {
    detail::sumRows(belief_.data(), rows, n, w.colsum, w.rowsum);
  }
  bool observed = false;
  for (const PhaseObservation& o : observations) {
    if (!observed && gamma != 0) {
      // An observation reweights bins unevenly: make the stored values the belief itself first.
      belief_.array() = belief_.array() * static_cast<float>(alpha) + static_cast<float>(gamma);
      alpha = 1;
      gamma = 0;
    }
    applyObservation(o, time_s, w.window);
    observed = true;
  }
  if (observed) detail::sumRows(belief_.data(), rows, n, w.colsum, w.rowsum);
  summarise(alpha, gamma, w.colsum, w.rowsum);
}

void PhaseTracker::summarise(double alpha, double gamma, const float* colsum, const float* rowsum) {
  const int n = phase_bins_;
  const int rows = static_cast<int>(belief_.rows());
  const double size = static_cast<double>(belief_.size());
  double total = alpha * detail::orderedSum(colsum, n) + gamma * size;
  Eigen::Map<const Eigen::VectorXf> cols(colsum, n), row_sums(rowsum, rows);
  const double floor = std::clamp(tables_->config().belief_floor, 0.0, 1.0);
  if (!(total > 0) || !std::isfinite(total)) {
    belief_.setConstant(static_cast<float>(1.0 / size));
    belief_scale_ = 1;
    belief_offset_ = 0;
    phase_marginal_.setConstant(1.0 / n);
    estimate_.stride_hz = tables_->frequencies().mean();
  } else {
    // Normalise, then spread `floor` of the belief uniformly (so a wrong lock can recover).
    belief_scale_ = alpha * (1 - floor) / total;
    belief_offset_ = gamma * (1 - floor) / total + floor / size;
    phase_marginal_ = (belief_scale_ * cols.cast<double>().array() + rows * belief_offset_).matrix();
    estimate_.stride_hz =
        (belief_scale_ * row_sums.cast<double>().array() + n * belief_offset_).matrix().dot(tables_->frequencies());
  }
  // Concentration of the whole marginal: near 1 for one sharp mode, near 0 for two modes half a cycle apart.
  const double c = phase_marginal_.dot(tables_->cosines()), s = phase_marginal_.dot(tables_->sines());
  estimate_.confidence = std::sqrt(c * c + s * s);
  // Phase: the mode, refined by the belief-weighted mean offset in a window around it.
  Eigen::Index mode = 0;
  phase_marginal_.maxCoeff(&mode);
  const int half = std::max(1, n * 15 / 100);
  double mass = 0, offset = 0;
  for (int j = -half; j <= half; ++j) {
    int i = static_cast<int>(mode) + j;
    i = i < 0 ? i + n : (i >= n ? i - n : i);
    mass += phase_marginal_[i];
    offset += j * phase_marginal_[i];
  }
  estimate_.phase = wrap01((static_cast<double>(mode) + (mass > 0 ? offset / mass : 0.0)) / n + output_offset_);
  estimate_.arc = tables_->reference().arcAtPhase(estimate_.phase);
}

void PhaseTracker::push(const PhaseTrackerEvent& e) {
  if (event_count_ < kMaxEventsPerUpdate) events_[event_count_++] = e;
}

void PhaseTracker::emitCrossings(double previous_time, double time) {
  const double before = monotone_progress_;
  double delta = estimate_.phase - wrap01(before);
  if (delta > 0.5) delta -= 1.0;
  if (delta <= -0.5) delta += 1.0;
  if (delta <= 0) return;  // the estimate never runs backwards in the event stream
  const double after = before + delta;
  monotone_progress_ = after;
  const double base = std::floor(before);
  const size_t k = tables_->reference().keyframe_phase.size();
  // Candidate crossing positions in (before, after], in increasing order: key-frames and cycle starts,
  // over the (at most two) cycles the step spans.
  for (double cycle = base; cycle <= std::floor(after) + 1e-12; cycle += 1.0) {
    for (size_t j = 0; j <= k; ++j) {
      // j == 0: the cycle start (right foot strike); j >= 1: key-frame j-1.
      const double x = cycle + (j == 0 ? 0.0 : tables_->reference().keyframe_phase[j - 1]);
      if (!(x > before && x <= after)) continue;
      const double t = previous_time + (x - before) / delta * (time - previous_time);
      PhaseTrackerEvent e;
      e.time_s = t;
      if (j == 0) {
        e.kind = PhaseTrackerEvent::Kind::StrideCompleted;
        e.stride_index = estimate_.stride_index;
        e.stride_duration_s = last_completion_time_ >= 0 ? t - last_completion_time_ : 0.0;
        last_completion_time_ = t;
        ++estimate_.stride_index;
      } else {
        e.kind = PhaseTrackerEvent::Kind::KeyFrame;
        e.keyframe = static_cast<int>(j - 1);
        e.stride_index = estimate_.stride_index;
      }
      push(e);
    }
  }
}

const PhaseEstimate& PhaseTracker::update(const double* y, double time_s,
                                          std::span<const PhaseObservation> observations) {
  event_count_ = 0;
  if (!std::isfinite(time_s)) return estimate_;
  const bool was_tracking =
      estimate_.status == TrackingStatus::Locked || estimate_.status == TrackingStatus::Coasting;
  double previous_time = last_time_;
  int steps = 0;
  if (started_) {
    const double dt = time_s - last_time_;
    if (!(dt > 0)) return estimate_;
    if (dt > tables_->config().max_coast_s) {
      // Too long to bridge: start again from a flat belief, keeping the stride count (and the offset).
      const std::int64_t strides = estimate_.stride_index;
      const double offset = output_offset_;
      reset();
      estimate_.stride_index = strides;
      output_offset_ = offset;
      if (was_tracking) {
        PhaseTrackerEvent e;
        e.kind = PhaseTrackerEvent::Kind::TrackingLost;
        e.time_s = previous_time;
        e.stride_index = strides;
        push(e);
      }
      estimate_.status = TrackingStatus::Lost;
    } else {
      steps = std::max(1, static_cast<int>(std::lround(dt * tables_->config().frame_rate_hz)));
    }
  }
  const bool continuing = started_ && steps > 0;
  started_ = true;
  last_time_ = time_s;
  advance(steps, y, observations, time_s);
  estimate_.frames_coasted = std::max(0, steps - 1);
  estimate_.time_s = time_s;
  if (y != nullptr) {
    // Distance at the estimated phase, interpolated between bins.
    const double x = wrap01(estimate_.phase - output_offset_) * phase_bins_;
    const int i0 = static_cast<int>(std::floor(x)) % phase_bins_;
    const int i1 = (i0 + 1) % phase_bins_;
    const double a = x - std::floor(x);
    estimate_.distance = (1 - a) * distance_[i0] + a * distance_[i1];
  } else {
    estimate_.distance = -1;
  }

  const bool tracking_now = continuing && was_tracking;
  if (tracking_now && estimate_.confidence < tables_->config().lost_confidence) {
    estimate_.status = TrackingStatus::Lost;
    PhaseTrackerEvent e;
    e.kind = PhaseTrackerEvent::Kind::TrackingLost;
    e.time_s = time_s;
    e.stride_index = estimate_.stride_index;
    push(e);
  } else if (tracking_now) {
    emitCrossings(previous_time, time_s);
    estimate_.status = y != nullptr ? TrackingStatus::Locked : TrackingStatus::Coasting;
  } else if (estimate_.confidence >= tables_->config().acquire_confidence && y != nullptr) {
    estimate_.status = TrackingStatus::Locked;
    monotone_progress_ = estimate_.phase;
    // A stride is measured between two crossings seen while locked: one ending before a loss does
    // not begin the next (that would measure the gap as part of a stride).
    last_completion_time_ = -1;
    PhaseTrackerEvent e;
    e.kind = PhaseTrackerEvent::Kind::TrackingAcquired;
    e.time_s = time_s;
    e.stride_index = estimate_.stride_index;
    push(e);
  } else if (estimate_.status != TrackingStatus::Lost) {
    estimate_.status = TrackingStatus::Acquiring;
  }
  return estimate_;
}

}  // namespace aspace::analysis
