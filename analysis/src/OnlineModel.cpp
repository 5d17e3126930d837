#include "aspace/analysis/OnlineModel.h"

#include <cmath>
#include <stdexcept>

namespace aspace::analysis {


PostureVariant postureVariantOf(const std::string& v) {
  if (const auto variant = BodyModel::variantFromName(v)) return *variant;
  throw std::invalid_argument("model variant '" + v + "': expected full-body-37 or lower-body-16");
}

std::shared_ptr<const OnlineModel> OnlineModel::fromActionModel(const ActionModel& model,
                                                               const TrackerCalibration& calibration,
                                                               double frame_rate_hz) {
  auto out = std::make_shared<OnlineModel>();
  const int n = model.dimension();
  if (!model.variant.empty()) {
    out->variant = postureVariantOf(model.variant);
  } else if (n == BodyModel::postureSize(PostureVariant::LowerBody)) {
    out->variant = PostureVariant::LowerBody;
  } else {
    out->variant = PostureVariant::FullBody;
  }
  if (n != BodyModel::postureSize(out->variant))
    throw std::invalid_argument("action model: posture dimension " + std::to_string(n) + ", expected " +
                                std::to_string(BodyModel::postureSize(out->variant)) + " for variant '" +
                                model.variant + "'");
  if (model.m < 1 || model.eigenvectors.rows() != n || model.eigenvectors.cols() < model.m)
    throw std::invalid_argument("action model: eigenvectors " + std::to_string(model.eigenvectors.rows()) + " x " +
                                std::to_string(model.eigenvectors.cols()) + ", expected " + std::to_string(n) +
                                " x >= m = " + std::to_string(model.m));
  out->mean = model.mean;
  out->projection = model.eigenvectors.leftCols(model.m).transpose();
  out->reference = PhaseReferenceBuilder::build(model, calibration.phase_bins, calibration.phase_offset);
  out->tracker = calibration.trackerConfig(frame_rate_hz);
  out->tracker_tables = std::make_shared<const PhaseTrackerTables>(out->reference, out->tracker);
  // Phases learned on the model's clock, moved onto the tracked one like the reference.
  auto moved = [&](HeelPeakPhase h) {
    if (h.known()) h.phase = h.phase + calibration.phase_offset - std::floor(h.phase + calibration.phase_offset);
    return h;
  };
  out->right_heel_peak = moved(model.rightHeelPeak);
  out->left_heel_peak = moved(model.leftHeelPeak);
  out->heel_peak_sd = calibration.heel_peak_sd;
  out->right_heel_trough = moved(model.rightHeelTrough);
  out->left_heel_trough = moved(model.leftHeelTrough);
  out->heel_trough_sd = calibration.heel_trough_sd;
  out->strike_delay_s = calibration.strike_delay_s;
  out->foot_off_delay_s = calibration.foot_off_delay_s;
  if (!(calibration.strike_delay_cycles >= 0) || !(calibration.strike_delay_cycles < 0.5))
    throw std::invalid_argument("tracker calibration: strike delay " + std::to_string(calibration.strike_delay_cycles) +
                                " cycles, expected 0 (use the delay in seconds) up to 0.5");
  out->strike_delay_cycles = calibration.strike_delay_cycles;
  if (!std::isfinite(calibration.session_bias_gain) || !(calibration.session_bias_prior >= 0))
    throw std::invalid_argument("tracker calibration: session bias gain " + std::to_string(calibration.session_bias_gain) +
                                ", prior " + std::to_string(calibration.session_bias_prior) +
                                ": expected a finite gain and a prior >= 0");
  out->session_bias_gain = calibration.session_bias_gain;
  out->session_bias_prior = calibration.session_bias_prior;
  out->reference_postures = PhaseReferenceBuilder::referencePostures(model, out->reference);
  out->reference_posture_rows = std::make_shared<const StrideDeviation::Reference>(out->reference_postures);
  // Group posture entries "<limb>.<angle>" by limb ("u" belongs to none).
  for (int i = 0; i < n; ++i) {
    const std::string name = BodyModel::entryName(out->variant, i);
    const auto dot = name.find('.');
    if (dot == std::string::npos) continue;
    const std::string limb = name.substr(0, dot);
    if (out->limb_names.empty() || out->limb_names.back() != limb) {
      out->limb_names.push_back(limb);
      out->limb_entries.emplace_back();
    }
    out->limb_entries.back().push_back(i);
  }
  if (out->variant == PostureVariant::FullBody)
    for (const ActionModel& v : model.variants)
      if (postureVariantOf(v.variant) == PostureVariant::LowerBody)
        out->lower_body = fromActionModel(v, calibration, frame_rate_hz);
  return out;
}

}  // namespace aspace::analysis
