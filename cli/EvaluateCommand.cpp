// `aspace evaluate --model MODEL TRIAL... [--json]`: runs the online stage's SessionTracker causally
// over each recording in-process, from its first frame, exactly as it would run live (frames from
// FileFrameSource at 30 Hz), and scores it with PhaseAccuracy against the file's right foot strikes
// (annotated events, else detected ones: "truth" says which). `--train FILE...` trains the model
// in-process instead (leave one walker out: train on the others, evaluate the one left out).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "WalkerTraining.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/PhaseAccuracy.h"
#include "aspace/model/ModelFile.h"
#include "aspace/analysis/SessionTracker.h"

namespace aspace::cli {
namespace {

using nlohmann::json;
using namespace aspace::analysis;

struct EvaluateOptions {
  std::string model;
  std::vector<std::string> train;
  std::string save_model;
  std::vector<std::string> trials;
  bool json_lines = false;
  std::string trace;  ///< per-frame CSV (for plotting where the phase error comes from)
  TrackerCalibration calibration;
};

/// Truth phase at t: linear between consecutive strikes; NaN outside annotated strides.
double truthPhase(const std::vector<double>& strikes, double t) {
  for (std::size_t s = 0; s + 1 < strikes.size(); ++s)
    if (t >= strikes[s] && t < strikes[s + 1]) return (t - strikes[s]) / (strikes[s + 1] - strikes[s]);
  return NAN;
}

json evaluateTrial(const std::shared_ptr<const analysis::OnlineModel>& model, const std::string& path,
                   std::ostream* trace) {
  const acquisition::Recording recording = acquisition::readRecording(path);
  const acquisition::FileFrameSource source(recording, 30.0);
  analysis::SessionTracker tracker(model, source.resampled().labels, recording.declared_up_axis, source.rate());
  PhaseAccuracyInput in;
  in.keyframe_count = static_cast<int>(model->reference.keyframe_phase.size());
  proto::MarkerFrame frame;
  std::vector<double> xyz(static_cast<std::size_t>(tracker.markerCount()) * 3);
  std::vector<PhaseEstimate> estimates;
  for (int k = 0; k < source.framesPerPass(); ++k) {
    source.fill(k, 0, frame);
    for (int i = 0; i < static_cast<int>(xyz.size()); ++i) {
      const bool missing = frame.missing_size() > i / 3 && frame.missing(i / 3);
      xyz[i] = missing || i >= frame.xyz_size() ? NAN : frame.xyz(i);
    }
    const PhaseEstimate& e = tracker.process(xyz.data(), frame.time_s());
    if (k == 0) in.first_frame_s = frame.time_s();
    in.frame_time_s.push_back(frame.time_s());
    in.frame_phase.push_back(e.phase);
    if (trace != nullptr) estimates.push_back(e);
    for (const PhaseTrackerEvent& ev : tracker.events()) {
      if (ev.kind == PhaseTrackerEvent::Kind::StrideCompleted) in.completion_times_s.push_back(ev.time_s);
      if (ev.kind == PhaseTrackerEvent::Kind::KeyFrame) in.keyframe_sequence.push_back(ev.keyframe);
      if (ev.kind == PhaseTrackerEvent::Kind::TrackingAcquired && in.acquired_s < 0) in.acquired_s = ev.time_s;
    }
  }
  std::string truth;
  in.annotated_strikes_s = rightFootStrikes(recording, truth);
  const PhaseAccuracyResult r = PhaseAccuracy::compute(in);
  for (const PhaseEstimate& e : estimates)
    *trace << path << ',' << e.time_s << ',' << e.phase << ',' << truthPhase(in.annotated_strikes_s, e.time_s) << ','
           << e.confidence << ',' << static_cast<int>(e.status) << ',' << e.stride_hz << ',' << e.distance << '\n';
  return {{"trial", path},
          {"truth", truth},
          {"frames", source.framesPerPass()},
          {"marker_set", tracker.markerSetName()},
          {"phase_rmse_pct", r.phase_rmse_pct},
          {"stride_start_error_ms", r.stride_start_error_ms},
          {"missed_strides", r.missed_strides},
          {"annotated_strikes", r.annotated_strikes},
          {"stride_events", in.completion_times_s.size()},
          {"frames_scored", r.frames_scored},
          {"heel_observations", tracker.heelObservations()},
          {"acquire_s", r.acquire_s},
          {"keyframe_order_errors", r.keyframe_order_errors}};
}

int runEvaluate(const EvaluateOptions& o) {
  if (o.model.empty() == o.train.empty())
    throw std::invalid_argument("give exactly one of --model MODEL or --train FILE...");
  const ActionModel action = o.model.empty() ? trainOnRecordings(o.train, &std::cerr) : model::ModelFile::load(o.model);
  if (!o.save_model.empty()) model::ModelFile::save(action, o.save_model);
  const auto model = analysis::OnlineModel::fromActionModel(action, o.calibration);
  std::ofstream trace_file;
  if (!o.trace.empty()) {
    trace_file.open(o.trace);
    if (!trace_file) throw std::runtime_error(o.trace + ": cannot open for writing");
    trace_file << "trial,time_s,phase,truth_phase,confidence,status,stride_hz,distance\n";
  }
  int failures = 0;
  double sq = 0, frames = 0;
  std::vector<double> starts;
  int missed = 0, strikes = 0, order_errors = 0;
  for (const std::string& trial : o.trials) {
    json j;
    try {
      j = evaluateTrial(model, trial, o.trace.empty() ? nullptr : &trace_file);
    } catch (const std::exception& e) {
      const std::string what = e.what();
      std::cerr << "error: " << (what.starts_with(trial) ? what : trial + ": " + what) << "\n";
      ++failures;
      continue;
    }
    if (j["phase_rmse_pct"].get<double>() >= 0) {
      sq += std::pow(j["phase_rmse_pct"].get<double>(), 2) * j["frames_scored"].get<int>();
      frames += j["frames_scored"].get<int>();
    }
    if (j["stride_start_error_ms"].get<double>() >= 0) starts.push_back(j["stride_start_error_ms"].get<double>());
    missed += j["missed_strides"].get<int>();
    strikes += j["annotated_strikes"].get<int>();
    order_errors += j["keyframe_order_errors"].get<int>();
    if (o.json_lines) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << trial << ": phase RMSE " << j["phase_rmse_pct"].get<double>() << " %, stride start error "
                << j["stride_start_error_ms"].get<double>() << " ms (median), missed strides "
                << j["missed_strides"].get<int>() << "/" << j["annotated_strikes"].get<int>() << ", acquire "
                << j["acquire_s"].get<double>() << " s, key-frame order errors "
                << j["keyframe_order_errors"].get<int>() << " (truth: " << j["truth"].get<std::string>() << ")\n";
    }
  }
  // Over all trials (stderr, so stdout stays one object per trial): frame-weighted RMSE and the
  // median of the per-trial stride-start medians.
  std::sort(starts.begin(), starts.end());
  const json summary = {{"type", "evaluate-summary"},
                        {"trials", o.trials.size() - failures},
                        {"phase_rmse_pct", frames > 0 ? std::sqrt(sq / frames) : -1.0},
                        {"stride_start_error_ms", starts.empty() ? -1.0 : starts[starts.size() / 2]},
                        {"missed_strides", missed},
                        {"annotated_strikes", strikes},
                        {"keyframe_order_errors", order_errors}};
  std::cerr << summary.dump() << "\n";
  return failures == 0 ? 0 : 1;
}

std::function<int()> configureEvaluate(CLI::App& sub) {
  auto o = std::make_shared<EvaluateOptions>();
  sub.add_option("trials", o->trials, "Recordings to track (any supported format)")->required();
  sub.add_option("--model", o->model, "Trained model file");
  sub.add_option("--train", o->train, "Train in-process on these recordings instead of --model")->expected(1, -1);
  sub.add_option("--save-model", o->save_model, "Write the model used to this file");
  sub.add_flag("--json", o->json_lines, "One JSON object per trial");
  sub.add_option("--trace", o->trace, "Write every frame's estimate and truth phase to this CSV file");
  sub.add_option("--likelihood-scale", o->calibration.likelihood_scale, "Tracker likelihood scale (calibrated default)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--min-stride-hz", o->calibration.min_stride_hz, "Speed prior: slowest stride frequency")->check(CLI::PositiveNumber);
  sub.add_option("--max-stride-hz", o->calibration.max_stride_hz, "Speed prior: fastest stride frequency")->check(CLI::PositiveNumber);
  sub.add_option("--heel-peak-sd", o->calibration.heel_peak_sd,
                 "SD (cycles) of heel-peak phase observations; 0 = posture only")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--frequency-bins", o->calibration.frequency_bins, "Tracker stride-frequency rows")->check(CLI::Range(1, 200));
  sub.add_option("--phase-bins", o->calibration.phase_bins, "Reference samples per cycle")->check(CLI::Range(8, 2000));
  return [o] { return runEvaluate(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(evaluate, "evaluate", "Track recordings causally in-process and score phase accuracy", configureEvaluate);

}  // namespace aspace::cli
