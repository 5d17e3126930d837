// `aspace evaluate --model MODEL TRIAL... [--json] [--marker-set PRESET|FILE] [--rate HZ] [--subject NAME]`: runs the online stage's SessionTracker causally
// over each recording in-process, from its first frame, exactly as it would run live (frames from
// FileFrameSource at 30 Hz), and scores it (TrialEvaluation) against the file's annotated right foot
// strikes, else the kinematic truth (VerticalContactDetector): "truth" says which. `--train FILE...`
// trains the model in-process instead (leave one walker out: train on the others, evaluate the one
// left out).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "AccuracySuite.h"
#include "Command.h"
#include "MarkerSetOption.h"
#include "TrialEvaluation.h"
#include "WalkerTraining.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/model/ModelFile.h"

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
  SuiteOptions suite;  ///< --suite: the accuracy benchmark (AccuracySuite)
  std::string marker_set;  ///< preset or JSON file; empty: the best preset per recording
  double rate = 0.0;       ///< recordings' rate when their files state none (AMC)
  std::string subject;     ///< several subjects in a file: this one only
};

/// The command line of a suite run as docs/accuracy.md prints it (options that change figures).
std::string suiteCommand(const EvaluateOptions& o, const CLI::App& sub) {
  std::string c = "aspace evaluate --suite " + o.suite.splits;
  for (const auto& r : o.suite.runs) c += " --run " + r;
  if (o.suite.tuning) c += " --tuning";
  for (const char* name : {"--likelihood-scale", "--min-stride-hz", "--max-stride-hz", "--heel-peak-sd", "--heel-trough-sd",
                           "--phase-offset", "--strike-delay-s", "--foot-off-delay-s", "--frequency-bins", "--phase-bins"})
    if (sub.count(name) > 0) c += std::string(" ") + name + " " + sub.get_option(name)->as<std::string>();
  return c;
}

// The per-trial figures summed over every trial evaluated.
struct EvaluateTotals {
  double sq = 0, frames = 0;
  std::vector<double> starts;
  int missed = 0, extra = 0, strikes = 0, order_errors = 0, unscored = 0, evaluated = 0;

  void add(const json& j) {
    ++evaluated;
    if (!j["scored"].get<bool>()) ++unscored;
    if (j["phase_rmse_pct"].get<double>() >= 0) {
      sq += std::pow(j["phase_rmse_pct"].get<double>(), 2) * j["frames_scored"].get<int>();
      frames += j["frames_scored"].get<int>();
    }
    if (j["stride_start_error_ms"].get<double>() >= 0) starts.push_back(j["stride_start_error_ms"].get<double>());
    missed += j["missed_strides"].get<int>();
    extra += j["extra_strides"].get<int>();
    strikes += j["annotated_strikes"].get<int>();
    order_errors += j["keyframe_order_errors"].get<int>();
  }
  // Over all trials: frame-weighted RMSE and the median of the per-trial stride-start medians.
  json summary() {
    std::sort(starts.begin(), starts.end());
    return {{"type", "evaluate-summary"},
            {"trials", evaluated},
            {"phase_rmse_pct", frames > 0 ? std::sqrt(sq / frames) : -1.0},
            {"stride_start_error_ms", starts.empty() ? -1.0 : starts[starts.size() / 2]},
            {"missed_strides", missed},
            {"extra_strides", extra},
            {"unscored_trials", unscored},
            {"annotated_strikes", strikes},
            {"keyframe_order_errors", order_errors}};
  }
};

void evaluatePrintTrial(const std::string& trial, const json& j, bool json_lines) {
  if (json_lines) {
    std::cout << j.dump() << "\n";
  } else if (!j["scored"].get<bool>()) {
    std::cout << trial << ": unscored (" << j["truth"].get<std::string>() << " truth: "
              << j["unscored_reason"].get<std::string>() << ")\n";
  } else {
    std::cout << trial << ": phase RMSE " << j["phase_rmse_pct"].get<double>() << " %, stride start error "
              << j["stride_start_error_ms"].get<double>() << " ms (median), missed strides "
              << j["missed_strides"].get<int>() << "/" << j["annotated_strikes"].get<int>() << ", extra "
              << j["extra_strides"].get<int>() << ", acquire "
              << j["acquire_s"].get<double>() << " s, key-frame order errors "
              << j["keyframe_order_errors"].get<int>() << " (truth: " << j["truth"].get<std::string>() << ", "
              << j["variant"].get<std::string>() << " body)\n";
  }
}

void evaluatePrintError(const std::string& trial, const std::exception& e) {
  const std::string what = e.what();
  std::cerr << "error: " << (what.starts_with(trial) ? what : trial + ": " + what) << "\n";
}

int runEvaluate(const EvaluateOptions& o) {
  if (!o.suite.splits.empty()) {
    if (!o.trials.empty() || !o.model.empty() || !o.train.empty())
      throw std::invalid_argument("--suite trains its own models: give no TRIAL, --model or --train with it");
    SuiteOptions suite = o.suite;
    suite.calibration = o.calibration;
    return runAccuracySuite(suite, std::cout, std::cerr);
  }
  if (o.trials.empty()) throw std::invalid_argument("give TRIAL... to track, or --suite SPLITS");
  if (o.model.empty() == o.train.empty())
    throw std::invalid_argument("give exactly one of --model MODEL or --train FILE...");
  const ActionModel action = o.model.empty() ? trainOnRecordings(o.train, &std::cerr) : model::ModelFile::load(o.model);
  if (!o.save_model.empty()) model::ModelFile::save(action, o.save_model);
  const auto model = analysis::OnlineModel::fromActionModel(action, o.calibration);
  std::ofstream trace_file;
  if (!o.trace.empty()) {
    trace_file.open(o.trace);
    if (!trace_file) throw std::runtime_error(o.trace + ": cannot open for writing");
    trace_file << kTraceHeader << "\n";
  }
  int failures = 0;
  EvaluateTotals totals;
  const MarkerSetSelection selection = selectMarkerSet(o.marker_set);
  acquisition::ReadOptions read;
  read.rate_hz = o.rate;
  read.subject = o.subject;
  for (const std::string& trial : o.trials) {
    std::vector<acquisition::Recording> parts;
    try {
      parts = acquisition::readSubjects(trial, read);
    } catch (const std::exception& e) {
      evaluatePrintError(trial, e);
      ++failures;
      continue;
    }
    for (const acquisition::Recording& part : parts) {
      json j;
      try {
        j = evaluateRecording(model, part, trialTruth(part), o.trace.empty() ? nullptr : &trace_file, selection.set);
      } catch (const std::exception& e) {
        evaluatePrintError(trial, e);
        ++failures;
        continue;
      }
      totals.add(j);
      evaluatePrintTrial(trial, j, o.json_lines);
    }
  }
  // Stderr, so stdout stays one object per trial.
  std::cerr << totals.summary().dump() << "\n";
  return failures == 0 ? 0 : 1;
}

std::function<int()> configureEvaluate(CLI::App& sub) {
  auto o = std::make_shared<EvaluateOptions>();
  sub.add_option("trials", o->trials, "Recordings to track (any supported format)");
  sub.add_option("--model", o->model, "Trained model file");
  sub.add_option("--train", o->train, "Train in-process on these recordings instead of --model")->expected(1, -1);
  sub.add_option("--save-model", o->save_model, "Write the model used to this file");
  sub.add_flag("--json", o->json_lines, "One JSON object per trial");
  sub.add_option("--trace", o->trace, "Write every frame's estimate and truth phase to this CSV file");
  sub.add_option("--marker-set", o->marker_set, "Marker-set preset or JSON file (default: the best preset per recording)");
  sub.add_option("--rate", o->rate, "Frame rate of recordings whose files state none (AMC)")->check(CLI::PositiveNumber);
  sub.add_option("--subject", o->subject, "Several subjects in a file: evaluate this one (default: each)");
  sub.add_option("--likelihood-scale", o->calibration.likelihood_scale, "Tracker likelihood scale (calibrated default)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--min-stride-hz", o->calibration.min_stride_hz, "Speed prior: slowest stride frequency")->check(CLI::PositiveNumber);
  sub.add_option("--max-stride-hz", o->calibration.max_stride_hz, "Speed prior: fastest stride frequency")->check(CLI::PositiveNumber);
  sub.add_option("--heel-peak-sd", o->calibration.heel_peak_sd,
                 "SD (cycles) of heel-peak phase observations; 0 = posture only")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--heel-trough-sd", o->calibration.heel_trough_sd,
                 "SD (cycles) of heel-trough phase observations (near foot off); 0 = off")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--phase-offset", o->calibration.phase_offset, "Cycles added to the model's phase (calibrated default)");
  sub.add_option("--strike-delay-s", o->calibration.strike_delay_s, "Foot strike event: heel peak + this (s), when --strike-delay-cycles is 0");
  sub.add_option("--strike-delay-cycles", o->calibration.strike_delay_cycles,
                 "Foot strike event: heel peak + this many cycles of the current stride instead (0: use --strike-delay-s)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--foot-off-delay-s", o->calibration.foot_off_delay_s, "Foot off event: heel trough + this (s)");
  sub.add_option("--session-bias-gain", o->calibration.session_bias_gain,
                 "Online per-session lag removal: phase moved by -gain x the mean heel-peak residual; 0 = off");
  sub.add_option("--session-bias-prior", o->calibration.session_bias_prior,
                 "Session bias: prior weight (in heel peaks) shrinking the mean residual toward 0")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--frequency-bins", o->calibration.frequency_bins, "Tracker stride-frequency rows")->check(CLI::Range(1, 200));
  sub.add_option("--phase-bins", o->calibration.phase_bins, "Reference samples per cycle")->check(CLI::Range(8, 2000));
  sub.add_option("--suite", o->suite.splits, "Accuracy benchmark over the held-out protocol (data/splits.json): Markdown on stdout");
  sub.add_option("--run", o->suite.runs, "With --suite: only this run (repeatable)");
  sub.add_flag("--tuning", o->suite.tuning, "With --suite: score the tuning walkers, each with a model of the other tuning walkers");
  sub.add_option("--suite-json", o->suite.json_out, "With --suite: write the figures as JSON to this file");
  sub.add_option("--against", o->suite.against,
                 "With --suite: compare with committed figures (docs/accuracy.json); exit 1 when one is worse than its tolerance");
  return [o, &sub] {
    o->suite.command = suiteCommand(*o, sub);
    return runEvaluate(*o);
  };
}

}  // namespace

ASPACE_REGISTER_COMMAND(evaluate, "evaluate", "Track recordings causally in-process and score phase accuracy", configureEvaluate);

}  // namespace aspace::cli
