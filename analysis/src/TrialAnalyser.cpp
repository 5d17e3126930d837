#include "aspace/analysis/TrialAnalyser.h"

#include "aspace/analysis/PostureExtractor.h"
#include "aspace/analysis/Resampler.h"

namespace aspace::analysis {

const char* TrialAnalysis::upAxisSourceName() const {
  switch (up_axis_source) {
    case UpAxisSource::Given: return "given";
    case UpAxisSource::Detected: return "detected";
    case UpAxisSource::Declared: return "declared";
    case UpAxisSource::Assumed: break;
  }
  return "assumed";
}

TrialAnalysis TrialAnalyser::analyse(const MarkerSequence& markers, double t0,
                                     const std::vector<double>& right_strike_events) const {
  TrialAnalysis out;
  {
    const auto present = MarkerSet::presentMarkers(markers);
    const LabelIndex labels(markers.labels, &present);
    if (options_.marker_set) {
      out.marker_set_ranking.push_back(MarkerSetCatalog::score(*options_.marker_set, labels));
    } else {
      out.marker_set_ranking = MarkerSetCatalog::rank(labels, options_.label_kind);
    }
    const MarkerSetScore& first = out.marker_set_ranking.front();
    // A given set is used whatever it resolves; a preset only when it is eligible.
    if (options_.marker_set || first.eligible) {
      out.marker_set.set = first.set;
      out.marker_set.binding = first.binding;
      out.marker_set.resolved = first.resolved;
      for (const auto& n : first.binding.notes()) out.warnings.push_back(n);
    }
  }
  // The same order as online (SessionTracker): what the caller says, else the data, else the file.
  UpAxisDetector d;
  const auto declared = UpAxis::declared(options_.declared_up_axis);
  if (options_.up_axis) {
    out.up_axis = *options_.up_axis;
    out.up_axis_source = TrialAnalysis::UpAxisSource::Given;
  } else if (out.marker_set.set && d.compute(markers, out.marker_set.binding).info() == UpAxisDetector::Status::Success) {
    out.up_axis = d.upAxis();
    out.up_axis_detected = true;
    out.up_axis_source = TrialAnalysis::UpAxisSource::Detected;
  } else if (declared) {
    out.up_axis = *declared;
    out.up_axis_source = TrialAnalysis::UpAxisSource::Declared;
  } else if (out.marker_set.set) {
    out.warnings.push_back("up axis: the joints do not show which way is up and the file declares none; +y assumed");
  }
  if (!out.marker_set.set) return out;
  const MarkerSetBinding& b = out.marker_set.binding;
  // Full body when its joints are there in at least half the frames the lower body is.
  int full_frames = 0, lower_frames = 0;
  JointFrame jf;
  const std::uint32_t full = BodyModel::requiredJoints(PostureVariant::FullBody);
  const std::uint32_t lower = BodyModel::requiredJoints(PostureVariant::LowerBody);
  for (int f = 0; f < markers.frameCount(); ++f) {
    b.computeJoints(markers.positions.row(f).data(), jf);
    full_frames += (jf.valid & full) == full;
    lower_frames += (jf.valid & lower) == lower;
  }
  if (b.coversFullBody() && full_frames > 0 && 2 * full_frames >= lower_frames)
    out.variant = PostureVariant::FullBody;
  else if (b.coversLowerBody() && lower_frames > 0)
    out.variant = PostureVariant::LowerBody;
  if (!out.variant) return out;

  out.resampled = Resampler(options_.rate_hz, options_.max_gap_s).resample(markers);
  PostureExtractor::Options po;
  po.variant = *out.variant;
  po.to_internal = out.up_axis.toInternal();
  out.postures = PostureExtractor(b, po, options_.rate_hz).extractAll(out.resampled);
  out.detected_strikes = FootStrikeDetector().detectAll(out.postures, t0);

  StrideSegmenter::Options so;
  so.rate_hz = options_.rate_hz;
  const StrideSegmenter segmenter(so);
  if (right_strike_events.size() >= 2) {
    out.strides = segmenter.segment(right_strike_events, t0, out.postures.frameCount(), "events");
  } else {
    std::vector<double> right;
    for (const auto& s : out.detected_strikes)
      if (s.right) right.push_back(s.time_s);
    out.strides = segmenter.segment(right, t0, out.postures.frameCount(), "detected");
  }
  return out;
}

}  // namespace aspace::analysis
