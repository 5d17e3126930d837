#include "aspace/analysis/SessionTracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aspace::analysis {

namespace {
// Session bias: residuals beyond this (cycles) are not a lag; the correction stays within the other.
constexpr double kMaxBiasResidual = 0.10;
constexpr double kMaxSessionBias = 0.05;

std::string joinJoints(const std::vector<Joint>& joints) {
  std::string s;
  for (Joint j : joints) s += (s.empty() ? "" : ", ") + std::string(jointName(index(j)));
  return s;
}

// The model's own variant when the labels give its posture, else the lower-body twin it carries
// when they give that; otherwise the error says what is missing and what would serve.
std::shared_ptr<const OnlineModel> modelFor(std::shared_ptr<const OnlineModel> model, const MarkerSetChoice& choice,
                                            std::size_t label_count) {
  if (choice.set == nullptr)
    throw std::invalid_argument("no marker-set preset matches the session's " + std::to_string(label_count) +
                                " labels (not even the pelvis resolves); write a marker-set file for them "
                                "(aspace marker-set suggest FILE --out SET.json) and give it with --marker-set");
  const auto& b = choice.binding;
  if (model->variant == PostureVariant::FullBody ? b.coversFullBody() : b.coversLowerBody()) return model;
  if (model->variant == PostureVariant::FullBody && b.coversLowerBody() && model->lower_body) return model->lower_body;
  std::string serve;
  if (b.coversLowerBody())
    serve = "; the model carries no lower-body variant: train one with `aspace train TRIALS --variant lower`";
  else
    serve = "; a marker-set file can name the markers for them (aspace marker-set suggest FILE --out SET.json, "
            "then --marker-set SET.json)";
  throw std::invalid_argument("marker set '" + b.setName() + "' on the session's labels cannot give the " +
                              std::string(BodyModel::variantName(model->variant)) +
                              "-body posture the model needs; missing joints: " + joinJoints(b.missingJoints()) + serve);
}
}  // namespace

MarkerSetChoice SessionTracker::bindLabels(const std::vector<std::string>& labels, const MarkerSet* marker_set) {
  return marker_set ? MarkerSetCatalog::use(*marker_set, labels) : MarkerSetCatalog::choose(labels);
}

SessionTracker::SessionTracker(std::shared_ptr<const OnlineModel> model, const std::vector<std::string>& labels,
                               char declared_up_axis, double rate_hz, const MarkerSet* marker_set)
    : SessionTracker(std::move(model), bindLabels(labels, marker_set), labels.size(), declared_up_axis, rate_hz) {}

SessionTracker::SessionTracker(std::shared_ptr<const OnlineModel> model, const MarkerSetChoice& choice,
                               std::size_t label_count, char declared_up_axis, double rate_hz)
    : model_(modelFor(std::move(model), choice, label_count)),
      binding_(choice.binding),
      declared_up_axis_(UpAxis::declared(declared_up_axis)),
      rate_hz_(rate_hz),
      tracker_(model_->tracker_tables ? PhaseTracker(model_->tracker_tables)
                                      : PhaseTracker(model_->reference, model_->tracker)),
      deviation_(model_->reference_posture_rows
                     ? StrideDeviation(model_->reference_posture_rows)
                     : StrideDeviation(model_->reference_postures)) {
  if (!(rate_hz > 0)) throw std::invalid_argument("session rate " + std::to_string(rate_hz) + " Hz, expected > 0");
  marker_set_ = binding_.setName();
  marker_count_ = binding_.markerCount();
  const int n = model_->dimension();
  posture_.resize(n);
  centred_.resize(n);
  y_.setZero(model_->m());
  rms_.resize(n);
  heel_landmark_[0] = binding_.resolves(Joint::RightHeel);
  heel_landmark_[1] = binding_.resolves(Joint::LeftHeel);
  limb_deviation_.setZero(static_cast<Eigen::Index>(model_->limb_names.size()));
}

void SessionTracker::reset() {
  tracker_.reset();
  for (auto& d : heel_peaks_) d.reset();
  for (auto& d : heel_troughs_) d.reset();
  bias_sum_ = 0;
  bias_count_ = 0;
  has_pending_.fill(false);
  foot_event_count_ = 0;
  deviation_.finish(rms_);
  if (extractor_) extractor_->reset();
  posture_valid_ = false;
  summary_ready_ = false;
}

void SessionTracker::addBiasResidual(double peak_phase, double peak_time) {
  // The tracked phase just before this peak is fused, carried back to the peak's time, on the
  // belief's own clock (without the offset already applied: no feedback through the estimate).
  const PhaseEstimate& before = tracker_.estimate();
  if (before.status != TrackingStatus::Locked) return;
  const double tracked = before.phase - tracker_.phaseOffset() + before.stride_hz * (peak_time - before.time_s);
  double r = tracked - peak_phase;
  r -= std::floor(r + 0.5);  // (−0.5, 0.5]
  if (std::abs(r) > kMaxBiasResidual) return;  // a false peak or a wrong lock, not a lag
  bias_sum_ += r;
  ++bias_count_;
}

void SessionTracker::queueFootEvent(FootEvent::Kind kind, bool right, double time_s) {
  const int k = (kind == FootEvent::Kind::Strike ? 0 : 2) + (right ? 0 : 1);
  // A newer event of the same foot and kind replaces one still waiting (never the case with delays
  // shorter than a stride).
  pending_[k] = {kind, right, time_s};
  has_pending_[k] = true;
}

void SessionTracker::useUpAxis(const UpAxis& up, UpAxisSource source) {
  up_axis_source_ = source;
  if (up_axis_ && *up_axis_ == up && extractor_) return;  // the declared axis confirmed: keep the filters
  up_axis_ = up;
  PostureExtractor::Options options;
  options.variant = model_->variant;
  options.to_internal = up.toInternal();
  extractor_.emplace(binding_, options, rate_hz_);
}

void SessionTracker::findUpAxis(const double* xyz) {
  // The data decide (UpAxisRule, one frame is enough); a declared axis serves until they can, and
  // a declaration the data contradict is reported, not followed.
  binding_.computeJoints(xyz, joints_);
  const auto v = UpAxisRule::headAboveFeet(joints_);
  if (const auto detected = v ? UpAxisRule::fromVector(*v) : std::nullopt) {
    up_axis_conflict_ = declared_up_axis_.has_value() && declared_up_axis_->axis != detected->axis;
    useUpAxis(*detected, UpAxisSource::Detected);
  } else if (declared_up_axis_ && up_axis_source_ == UpAxisSource::None) {
    useUpAxis(*declared_up_axis_, UpAxisSource::Declared);
  }
}

const PhaseEstimate& SessionTracker::process(const double* xyz, double time_s) {
  posture_valid_ = false;
  summary_ready_ = false;
  if (xyz != nullptr && up_axis_source_ != UpAxisSource::Detected) findUpAxis(xyz);
  if (xyz != nullptr && extractor_) posture_valid_ = extractor_->extract(xyz, posture_.data());
  if (posture_valid_) {
    centred_ = posture_ - model_->mean;
    y_.noalias() = model_->projection * centred_;
  }
  // Per foot, the heel's peak (farthest in front of the pelvis, just before its strike) and trough
  // (farthest behind it, near its foot off), each seen one frame late: an observation of the phase
  // at its own time, and a foot event a calibrated delay after it.
  int observed = 0;
  foot_event_count_ = 0;
  for (int k = 0; k < 4; ++k)
    if (has_pending_[k] && pending_[k].time_s <= time_s) {
      foot_events_[foot_event_count_++] = pending_[k];
      has_pending_[k] = false;
    }
  const HeelPeakPhase* peak_phase[2] = {&model_->right_heel_peak, &model_->left_heel_peak};
  const HeelPeakPhase* trough_phase[2] = {&model_->right_heel_trough, &model_->left_heel_trough};
  for (int side = 0; side < 2; ++side) {
    const double forward = posture_valid_ ? StrikePhaseEstimator::forwardDistance(extractor_->lastJoints(), side == 0,
                                                                                  heel_landmark_[side])
                                          : NAN;
    if (heel_peaks_[side].update(forward, time_s)) {
      const double t = heel_peaks_[side].peakTime();
      const double hz = tracker_.estimate().stride_hz;
      const double delay = model_->strike_delay_cycles > 0 && hz > 0 ? model_->strike_delay_cycles / hz : model_->strike_delay_s;
      queueFootEvent(FootEvent::Kind::Strike, side == 0, t + delay);
      if (model_->session_bias_gain != 0 && peak_phase[side]->known()) addBiasResidual(peak_phase[side]->phase, t);
      if (model_->heel_peak_sd > 0 && peak_phase[side]->known())
        observations_[observed++] = {peak_phase[side]->phase, t, model_->heel_peak_sd};
    }
    if (heel_troughs_[side].update(-forward, time_s)) {
      const double t = heel_troughs_[side].peakTime();
      queueFootEvent(FootEvent::Kind::FootOff, side == 0, t + model_->foot_off_delay_s);
      if (model_->heel_trough_sd > 0 && trough_phase[side]->known())
        observations_[observed++] = {trough_phase[side]->phase, t, model_->heel_trough_sd};
    }
  }
  for (int k = 0; k < 4; ++k)  // found this frame, due by now
    if (has_pending_[k] && pending_[k].time_s <= time_s) {
      foot_events_[foot_event_count_++] = pending_[k];
      has_pending_[k] = false;
    }
  heel_observations_ += static_cast<std::uint64_t>(observed);
  if (model_->session_bias_gain != 0 && bias_count_ > 0) {
    // The mean residual shrunk toward 0 by the prior; bounded so that a session of false peaks
    // cannot move the phase by more than a few frames.
    const double bias = bias_sum_ / (bias_count_ + model_->session_bias_prior);
    tracker_.setPhaseOffset(std::clamp(-model_->session_bias_gain * bias, -kMaxSessionBias, kMaxSessionBias));
  }
  const PhaseEstimate& e = tracker_.update(posture_valid_ ? y_.data() : nullptr, time_s,
                                           std::span<const PhaseObservation>(observations_.data(), observed));
  for (const PhaseTrackerEvent& ev : tracker_.events()) {
    if (ev.kind != PhaseTrackerEvent::Kind::StrideCompleted) continue;
    const int frames = deviation_.finish(rms_);
    if (frames > 0 && e.status == TrackingStatus::Locked) {
      for (std::size_t l = 0; l < model_->limb_entries.size(); ++l) {
        double sum = 0;
        int count = 0;
        for (int i : model_->limb_entries[l])
          if (std::isfinite(rms_[i])) {
            sum += rms_[i] * rms_[i];
            ++count;
          }
        limb_deviation_[static_cast<Eigen::Index>(l)] = count ? std::sqrt(sum / count) : NAN;
      }
      summary_ready_ = true;
      summary_stride_ = ev.stride_index;
    }
  }
  if (posture_valid_ && e.status == TrackingStatus::Locked) deviation_.add(posture_.data(), e.phase);
  return e;
}

}  // namespace aspace::analysis
