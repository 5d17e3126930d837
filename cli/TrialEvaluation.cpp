#include "TrialEvaluation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/SampleStatistics.h"
#include "aspace/analysis/SessionTracker.h"
#include "aspace/analysis/TrialAnalyser.h"
#include "aspace/analysis/VerticalContactDetector.h"

namespace aspace::cli {

using nlohmann::json;
using namespace aspace::analysis;

const char* const kTraceHeader = "trial,time_s,phase,truth_phase,confidence,status,stride_hz,distance,scored";

namespace {
// Annotated and kinematic strikes further apart than this share of a stride disagree (flagged).
constexpr double kTruthDisagreement = 0.10;
// A foot event within this of its truth counts as found (events farther off are missed + extra).
constexpr double kEventWindowS = 0.2;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// Median, p95 of |error| and signed median of an event match, in ms.
json summary(const EventMatch& m) {
  std::vector<double> signed_ms, magnitude;
  for (double e : m.errors_s) {
    signed_ms.push_back(1000.0 * e);
    magnitude.push_back(1000.0 * std::fabs(e));
  }
  return {{"truth_events", m.truth},
          {"matched", static_cast<int>(m.errors_s.size())},
          {"missed", m.missed},
          {"extra", m.extra},
          {"median_abs_ms", number(SampleStatistics::median(magnitude))},
          {"p95_abs_ms", number(SampleStatistics::percentile(magnitude, 0.95))},
          {"bias_ms", number(SampleStatistics::median(signed_ms))},
          {"errors_ms", signed_ms}};
}

}  // namespace

json truthCheck(const TrialTruth& t) {
  if (t.kinematic_strikes[0].empty() && t.kinematic_strikes[1].empty()) return json(nullptr);
  json out;
  json sides = json::object();
  std::vector<double> all_ms;
  double worst_fraction = 0;
  std::string worst_at;
  int truth_events = 0, missed = 0;
  for (int side = 0; side < 2; ++side) {
    const auto& annotated = t.annotated_strikes[side];
    if (annotated.empty()) continue;
    // Stride duration for the share: the annotated strides of this foot, else the kinematic ones.
    std::vector<double> lengths;
    for (std::size_t k = 0; k + 1 < annotated.size(); ++k) lengths.push_back(annotated[k + 1] - annotated[k]);
    const auto& kin = t.kinematic_strikes[side];
    if (lengths.empty())
      for (std::size_t k = 0; k + 1 < kin.size(); ++k) lengths.push_back(kin[k + 1] - kin[k]);
    const double stride = lengths.empty() ? 1.0 : SampleStatistics::median(lengths);
    // Only annotated strikes inside the span the kinematic truth covers can be missed by it (at the
    // trial's edges it may lack the swing before, or the stance after, a strike).
    const double from = kin.empty() ? 1e300 : kin.front() - 0.5 * stride;
    const double to = kin.empty() ? -1e300 : kin.back() + 0.5 * stride;
    const EventMatch m = EventMatch::match(annotated, kin, 0.5 * stride, from, to);
    truth_events += m.truth;
    missed += m.missed;
    std::vector<double> side_ms;
    for (double e : m.errors_s) side_ms.push_back(1000.0 * e);
    sides[side == 0 ? "right" : "left"] = {{"landmark", t.kinematic_heel[side] ? "heel" : "ankle"},
                                           {"annotated_strikes", static_cast<int>(annotated.size())},
                                           {"within_kinematic_span", m.truth},
                                           {"missed", m.missed},
                                           {"errors_ms", side_ms}};
    for (double e : m.errors_s) {
      all_ms.push_back(1000.0 * e);
      if (std::fabs(e) / stride > worst_fraction) {
        worst_fraction = std::fabs(e) / stride;
        std::ostringstream at;
        at << (side == 0 ? "right" : "left") << " strike, " << std::lround(1000.0 * e) << " ms";
        worst_at = at.str();
      }
    }
  }
  if (truth_events == 0) return json(nullptr);
  std::vector<double> magnitude;
  for (double e : all_ms) magnitude.push_back(std::fabs(e));
  out["annotated_strikes"] = static_cast<int>(t.annotated_strikes[0].size() + t.annotated_strikes[1].size());
  out["within_kinematic_span"] = truth_events;
  out["matched"] = static_cast<int>(all_ms.size());
  out["median_abs_ms"] = number(SampleStatistics::median(magnitude));
  out["p95_abs_ms"] = number(SampleStatistics::percentile(magnitude, 0.95));
  out["bias_ms"] = number(SampleStatistics::median(all_ms));
  out["errors_ms"] = all_ms;
  out["worst_share_of_stride"] = worst_fraction;
  out["sides"] = sides;
  const bool flagged = missed > 0 || worst_fraction > kTruthDisagreement;
  out["flagged"] = flagged;
  if (missed > 0)
    out["flag"] = std::to_string(missed) + " annotated strike(s) without a kinematic strike within half a stride";
  else if (flagged)
    out["flag"] = "kinematic truth disagrees with the annotations by " + std::to_string(std::lround(100 * worst_fraction)) +
                  " % of a stride (" + worst_at + ")";
  return out;
}

TrialTruth trialTruth(const acquisition::Recording& rec) {
  TrialTruth t;
  for (int side = 0; side < 2; ++side) {
    t.annotated_strikes[side] = acquisition::footStrikeTimes(rec, side == 0);
    t.annotated_offs[side] = acquisition::footOffTimes(rec, side == 0);
  }
  // The kinematic truth on the file's own samples: no resampling to 30 Hz, no tracker.
  TrialAnalyser::Options o;
  o.rate_hz = rec.rate();
  o.declared_up_axis = rec.declared_up_axis;
  const TrialAnalysis a = TrialAnalyser(o).analyse(rec.markers, rec.timeOfRow(0), {});
  if (!a.marker_set.set) {
    t.kinematic_problem = "no marker-set preset matches the labels";
  } else if (!a.variant) {
    t.kinematic_problem = "the labels give no lower body";
  } else {
    const VerticalContactDetector detector;
    for (int side = 0; side < 2; ++side) {
      t.kinematic_strikes[side] = detector.detect(a.postures, side == 0, rec.timeOfRow(0));
      t.kinematic_heel[side] = VerticalContactDetector::usesHeel(a.postures, side == 0);
    }
    if (t.kinematic_strikes[0].size() < 2) t.kinematic_problem = "fewer than two right contacts found";
  }
  return t;
}

TrackerRun runTracker(const std::shared_ptr<const OnlineModel>& model, const acquisition::Recording& recording,
                      const MarkerSet* given) {
  const acquisition::FileFrameSource source(recording, 30.0);
  // As capture does: the given set, else the preset chosen offline with every marker's samples at
  // hand. Labels alone may still fit a preset when their markers never have a sample (inspect says
  // "none" then): refused here as well, so evaluate never tracks what inspect cannot resolve.
  const MarkerSet* set = given ? given : MarkerSetCatalog::choose(recording.markers, recording.labelKind()).set;
  if (!set)
    throw std::invalid_argument("no marker-set preset resolves the pelvis from the markers with samples (" +
                                std::to_string(recording.markers.markerCount()) +
                                " labels); write a marker-set file (aspace marker-set suggest FILE --out SET.json) "
                                "and give it with --marker-set");
  SessionTracker tracker(model, source.resampled().labels, recording.declared_up_axis, source.rate(), set);
  TrackerRun run;
  run.marker_set = tracker.markerSetName();
  run.variant = std::string(BodyModel::variantName(tracker.model().variant));
  run.frames = source.framesPerPass();
  run.track.keyframe_count = static_cast<int>(model->reference.keyframe_phase.size());
  proto::MarkerFrame frame;
  std::vector<double> xyz(static_cast<std::size_t>(tracker.markerCount()) * 3);
  for (int k = 0; k < source.framesPerPass(); ++k) {
    source.fill(k, 0, frame);
    for (int i = 0; i < static_cast<int>(xyz.size()); ++i) {
      const bool missing = frame.missing_size() > i / 3 && frame.missing(i / 3);
      xyz[i] = missing || i >= frame.xyz_size() ? NAN : frame.xyz(i);
    }
    const PhaseEstimate& e = tracker.process(xyz.data(), frame.time_s());
    if (k == 0) run.track.first_frame_s = frame.time_s();
    run.track.frame_time_s.push_back(frame.time_s());
    run.track.frame_phase.push_back(e.phase);
    run.estimates.push_back(e);
    for (const PhaseTrackerEvent& ev : tracker.events()) {
      if (ev.kind == PhaseTrackerEvent::Kind::StrideCompleted) run.track.completion_times_s.push_back(ev.time_s);
      if (ev.kind == PhaseTrackerEvent::Kind::KeyFrame) run.track.keyframe_sequence.push_back(ev.keyframe);
      if (ev.kind == PhaseTrackerEvent::Kind::TrackingAcquired && run.track.acquired_s < 0) run.track.acquired_s = ev.time_s;
    }
    for (const FootEvent& f : tracker.footEvents())
      (f.kind == FootEvent::Kind::Strike ? run.detected_strikes : run.detected_offs)[f.right ? 0 : 1].push_back(f.time_s);
  }
  run.heel_observations = tracker.heelObservations();
  return run;
}

json scoreAgainst(const TrackerRun& run, const std::vector<double>& truth, int keyframe_count) {
  PhaseAccuracyInput in = run.track;
  in.truth_strikes_s = truth;
  in.keyframe_count = keyframe_count;
  const PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  json j = {{"phase_rmse_pct", r.phase_rmse_pct},
            {"stride_start_error_ms", r.stride_start_error_ms},
            {"stride_start_p95_ms", r.stride_start_p95_ms},
            {"stride_start_bias_ms", r.stride_start_error_ms >= 0 ? json(r.stride_start_bias_ms) : json(nullptr)},
            {"stride_start_errors_ms", r.stride_start_errors_ms},
            {"stride_phase_rmse_pct", r.stride_phase_rmse_pct},
            {"missed_strides", r.missed_strides},
            {"extra_strides", r.extra_strides},
            {"annotated_strikes", r.annotated_strikes},
            {"truth_strides", r.truth_strides},
            {"frames_scored", r.frames_scored},
            {"acquire_s", r.acquire_s},
            {"keyframe_order_errors", r.keyframe_order_errors},
            {"scored", r.unscored_reason.empty()}};
  if (!r.unscored_reason.empty()) j["unscored_reason"] = r.unscored_reason;
  return j;
}

json evaluateTrial(const std::shared_ptr<const OnlineModel>& model, const std::string& path, std::ostream* trace) {
  const acquisition::Recording recording = acquisition::readRecording(path);
  return evaluateRecording(model, recording, trialTruth(recording), trace);
}

json evaluateRecording(const std::shared_ptr<const OnlineModel>& model, const acquisition::Recording& recording,
                       const TrialTruth& truth, std::ostream* trace, const MarkerSet* marker_set) {
  const std::string& path = recording.file;
  const TrackerRun run = runTracker(model, recording, marker_set);
  const int keyframes = static_cast<int>(model->reference.keyframe_phase.size());

  json by_truth = json::object();
  if (truth.hasAnnotated()) by_truth["events"] = scoreAgainst(run, truth.annotated_strikes[0], keyframes);
  json kinematic = scoreAgainst(run, truth.kinematic_strikes[0], keyframes);
  if (!truth.kinematic_problem.empty()) {
    kinematic["scored"] = false;
    kinematic["unscored_reason"] = truth.kinematic_problem;
  }
  kinematic["landmark"] = {{"right", truth.kinematic_heel[0] ? "heel" : "ankle"},
                           {"left", truth.kinematic_heel[1] ? "heel" : "ankle"}};
  by_truth["kinematic"] = kinematic;
  const std::string primary = truth.hasAnnotated() ? "events" : "kinematic";
  const std::vector<double>& primary_strikes = truth.hasAnnotated() ? truth.annotated_strikes[0] : truth.kinematic_strikes[0];

  // The tracker's foot events against the annotations where the file has them, else the kinematic truth.
  json detectors = json::object();
  const double t_begin = run.track.frame_time_s.empty() ? 0 : run.track.frame_time_s.front();
  const double t_end = run.track.frame_time_s.empty() ? 0 : run.track.frame_time_s.back();
  for (int side = 0; side < 2; ++side) {
    const char* foot = side == 0 ? "right" : "left";
    const bool annotated = !truth.annotated_strikes[side].empty();
    const auto& strike_truth = annotated ? truth.annotated_strikes[side] : truth.kinematic_strikes[side];
    json s = summary(EventMatch::match(strike_truth, run.detected_strikes[side], kEventWindowS, t_begin + 0.1, t_end - 0.1));
    s["truth"] = annotated ? "events" : "kinematic";
    detectors[std::string("strike_") + foot] = s;
    if (!truth.annotated_offs[side].empty()) {
      json o = summary(EventMatch::match(truth.annotated_offs[side], run.detected_offs[side], kEventWindowS, t_begin + 0.1,
                                         t_end - 0.1));
      o["truth"] = "events";
      detectors[std::string("foot_off_") + foot] = o;
    }
  }

  json j = by_truth[primary];
  j["trial"] = path;
  j["truth"] = primary;
  j["frames"] = run.frames;
  j["marker_set"] = run.marker_set;
  j["subject"] = recording.subject;
  j["variant"] = run.variant;
  j["warnings"] = recording.warnings;
  j["stride_events"] = run.track.completion_times_s.size();
  j["heel_observations"] = run.heel_observations;
  j["by_truth"] = by_truth;
  j["truth_check"] = truthCheck(truth);
  j["detectors"] = detectors;
  if (trace != nullptr) {
    for (const PhaseEstimate& e : run.estimates) {
      const double truth_phase = PhaseAccuracy::truthPhase(primary_strikes, e.time_s);
      const bool scored = run.track.acquired_s >= 0 && e.time_s >= run.track.acquired_s && std::isfinite(truth_phase);
      *trace << path << ',' << e.time_s << ',' << e.phase << ',' << truth_phase << ',' << e.confidence << ','
             << static_cast<int>(e.status) << ',' << e.stride_hz << ',' << e.distance << ',' << (scored ? 1 : 0) << '\n';
    }
  }
  return j;
}

}  // namespace aspace::cli
