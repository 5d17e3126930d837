#include "AccuracySuite.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "TrialEvaluation.h"
#include "WalkerTraining.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/SampleStatistics.h"

namespace aspace::cli {

using nlohmann::json;
using analysis::SampleStatistics;

namespace {

// How much worse than the committed figures a rerun may be before --against fails.
struct Tolerance {
  const char* field;
  double allowed;  // in the field's unit
};
constexpr Tolerance kTolerances[] = {{"phase_rmse_pct", 0.25},      {"stride_start_median_ms", 5.0},
                                     {"stride_start_p95_ms", 10.0}, {"missed", 0.0},
                                     {"extra", 0.0},                {"acquire_median_s", 0.1},
                                     {"keyframe_order_errors", 0.0}};

const char* const kTruths[] = {"events", "kinematic"};
const char* truthTitle(const std::string& t) {
  return t == "events" ? "annotated foot strikes" : "kinematic contacts (heel/ankle height)";
}

struct Walker {
  std::string id, source, notes;
  std::vector<std::string> trials, other_encodings;  // absolute paths
  bool train = true;
  bool tuning = false;
};

struct Run {
  std::string name, variant = "lower";
  bool leave_one_out = false;
  std::set<std::string> train_sources, score_sources;
};

struct Splits {
  std::string path;
  int min_strides = 3;
  std::vector<Walker> walkers;
  std::vector<Run> runs;
};

// A JSON file, or `FILE: cannot open` / `FILE: not JSON (...)`.
json suiteReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not JSON (" + std::string(e.what()) + ")");
  }
}

Splits readSplits(const std::string& path) {
  json j = suiteReadJson(path);
  Splits s;
  s.path = path;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  auto fail = [&](const std::string& why) { return std::runtime_error(path + ": " + why); };
  if (!j.is_object() || !j.contains("walkers") || !j["walkers"].is_array()) throw fail("expected an object with \"walkers\"");
  s.min_strides = j.value("min_strides", 3);
  if (s.min_strides < 1) throw fail("min_strides " + std::to_string(s.min_strides) + ", expected >= 1");
  std::set<std::string> tuning;
  for (const auto& t : j.value("tuning_walkers", json::array())) tuning.insert(t.get<std::string>());
  std::set<std::string> seen;
  for (const auto& w : j["walkers"]) {
    Walker walker;
    walker.id = w.value("id", "");
    if (walker.id.empty()) throw fail("a walker without \"id\"");
    if (!seen.insert(walker.id).second) throw fail("walker '" + walker.id + "' listed twice");
    walker.source = w.value("source", "");
    walker.notes = w.value("notes", "");
    walker.train = w.value("train", true);
    walker.tuning = tuning.count(walker.id) > 0;
    for (const auto& t : w.value("trials", json::array())) walker.trials.push_back((dir / t.get<std::string>()).string());
    for (const auto& t : w.value("other_encodings", json::array()))
      walker.other_encodings.push_back((dir / t.get<std::string>()).string());
    if (walker.trials.empty()) throw fail("walker '" + walker.id + "' has no trials");
    s.walkers.push_back(std::move(walker));
  }
  for (const std::string& t : tuning)
    if (!seen.count(t)) throw fail("tuning walker '" + t + "' is not among the walkers");
  for (const auto& r : j.value("runs", json::array())) {
    Run run;
    run.name = r.value("name", "");
    run.variant = r.value("variant", "lower");
    if (r.contains("train_sources")) {
      for (const auto& x : r["train_sources"]) run.train_sources.insert(x.get<std::string>());
      for (const auto& x : r.value("score_sources", json::array())) run.score_sources.insert(x.get<std::string>());
    } else {
      run.leave_one_out = true;
    }
    if (run.name.empty()) throw fail("a run without \"name\"");
    s.runs.push_back(std::move(run));
  }
  return s;
}

// A recording read once, with its truths (or why it cannot be read).
struct Trial {
  std::unique_ptr<acquisition::Recording> recording;
  TrialTruth truth;
  std::string error;
};

class TrialCache {
 public:
  const Trial& get(const std::string& path) {
    auto& slot = trials_[path];
    if (!slot) {
      slot = std::make_unique<Trial>();
      try {
        slot->recording = std::make_unique<acquisition::Recording>(acquisition::readRecording(path));
        slot->truth = trialTruth(*slot->recording);
      } catch (const std::exception& e) {
        slot->recording.reset();
        slot->error = e.what();
      }
    }
    return *slot;
  }

 private:
  std::map<std::string, std::unique_ptr<Trial>> trials_;
};

std::string relative(const std::string& path, const Splits& s) {
  const auto dir = std::filesystem::path(s.path).parent_path();
  return std::filesystem::path(path).lexically_relative(dir).string();
}

// One walker's (or a pool's) figures against one truth.
struct Tally {
  double sq = 0;
  long frames = 0;
  std::vector<double> stride_rmse, start_ms;
  int missed = 0, extra = 0, strikes = 0, strides = 0, order_errors = 0, trials = 0, never_locked = 0;
  std::vector<double> acquire;
  std::vector<std::string> problems;

  void add(const json& t, const std::string& trial) {
    ++trials;
    strides += t.value("truth_strides", 0);
    if (!t.value("scored", false)) {
      problems.push_back(trial + ": " + t.value("unscored_reason", std::string("unscored")));
      if (t.value("unscored_reason", std::string()) == "the tracker never locked") ++never_locked;
      return;
    }
    const int n = t["frames_scored"].get<int>();
    sq += std::pow(t["phase_rmse_pct"].get<double>(), 2) * n;
    frames += n;
    for (double x : t["stride_phase_rmse_pct"]) stride_rmse.push_back(x);
    for (double x : t["stride_start_errors_ms"]) start_ms.push_back(x);
    missed += t["missed_strides"].get<int>();
    extra += t["extra_strides"].get<int>();
    strikes += t["annotated_strikes"].get<int>();
    order_errors += t["keyframe_order_errors"].get<int>();
    if (t["acquire_s"].get<double>() >= 0) acquire.push_back(t["acquire_s"].get<double>());
  }
  void merge(const Tally& o) {
    sq += o.sq;
    frames += o.frames;
    stride_rmse.insert(stride_rmse.end(), o.stride_rmse.begin(), o.stride_rmse.end());
    start_ms.insert(start_ms.end(), o.start_ms.begin(), o.start_ms.end());
    missed += o.missed;
    extra += o.extra;
    strikes += o.strikes;
    strides += o.strides;
    order_errors += o.order_errors;
    trials += o.trials;
    never_locked += o.never_locked;
    acquire.insert(acquire.end(), o.acquire.begin(), o.acquire.end());
  }
};

json sampleJson(const std::vector<double>& v) {
  const auto s = SampleStatistics::summarise(v);
  json j = {{"n", s.n}, {"mean", s.mean}, {"sd", s.sd}};
  if (s.has_ci) j["ci95"] = {s.ci_low, s.ci_high};
  return j;
}

json tallyJson(const Tally& t, int min_strides, const std::string& training_problem) {
  json j;
  j["trials"] = t.trials;
  j["strides"] = t.strides;
  std::string reason;
  if (!training_problem.empty()) reason = training_problem;
  else if (t.strides < min_strides)
    reason = std::to_string(t.strides) + " stride(s) of this truth, fewer than " + std::to_string(min_strides);
  else if (t.frames == 0)
    reason = t.problems.empty() ? "no frame scored" : t.problems.front();
  j["scored"] = reason.empty();
  if (!reason.empty()) {
    j["reason"] = reason;
    return j;
  }
  std::vector<double> magnitude;
  for (double e : t.start_ms) magnitude.push_back(std::fabs(e));
  j["phase_rmse_pct"] = std::sqrt(t.sq / static_cast<double>(t.frames));
  j["frames_scored"] = t.frames;
  j["stride_phase_rmse_pct"] = sampleJson(t.stride_rmse);
  j["stride_start_median_ms"] = magnitude.empty() ? json(nullptr) : json(SampleStatistics::median(magnitude));
  j["stride_start_p95_ms"] = magnitude.empty() ? json(nullptr) : json(SampleStatistics::percentile(magnitude, 0.95));
  j["stride_start_bias_ms"] = t.start_ms.empty() ? json(nullptr) : json(SampleStatistics::median(t.start_ms));
  j["stride_start_signed_ms"] = sampleJson(t.start_ms);
  j["missed"] = t.missed;
  j["strikes"] = t.strikes;
  j["extra"] = t.extra;
  j["keyframe_order_errors"] = t.order_errors;
  j["acquire_median_s"] = t.acquire.empty() ? json(nullptr) : json(SampleStatistics::median(t.acquire));
  j["acquire_max_s"] = t.acquire.empty() ? json(nullptr) : json(*std::max_element(t.acquire.begin(), t.acquire.end()));
  j["never_locked"] = t.never_locked;
  if (!t.problems.empty()) j["trial_problems"] = t.problems;
  return j;
}

// Foot-event detectors against their truth, pooled.
struct EventTally {
  std::vector<double> errors_ms;
  int truth = 0, missed = 0, extra = 0;
  void add(const json& d) {
    truth += d["truth_events"].get<int>();
    missed += d["missed"].get<int>();
    extra += d["extra"].get<int>();
    for (double e : d["errors_ms"]) errors_ms.push_back(e);
  }
  json toJson() const {
    std::vector<double> magnitude;
    for (double e : errors_ms) magnitude.push_back(std::fabs(e));
    json j = {{"truth_events", truth}, {"matched", static_cast<int>(errors_ms.size())}, {"missed", missed}, {"extra", extra}};
    if (!magnitude.empty()) {
      j["median_abs_ms"] = SampleStatistics::median(magnitude);
      j["p95_abs_ms"] = SampleStatistics::percentile(magnitude, 0.95);
      j["bias_ms"] = SampleStatistics::median(errors_ms);
      j["signed_ms"] = sampleJson(errors_ms);
      j["errors_ms"] = errors_ms;
    }
    return j;
  }
};

// ---- Markdown -------------------------------------------------------------------------------

std::string fixed(const json& v, int digits) {
  if (!v.is_number()) return "—";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v.get<double>();
  return s.str();
}

std::string sampleCell(const json& s, int digits) {
  if (!s.is_object() || s.value("n", 0) == 0) return "—";
  std::string out = fixed(s["mean"], digits) + " ± " + fixed(s["sd"], digits);
  if (s.contains("ci95")) out += " [" + fixed(s["ci95"][0], digits) + ", " + fixed(s["ci95"][1], digits) + "]";
  return out;
}

void printTable(std::ostream& out, const json& run, const std::string& truth) {
  out << "\n**" << run["name"].get<std::string>() << ", against " << truthTitle(truth) << "**\n\n";
  out << "| walker | trials | strides | phase RMSE % | per stride: mean ± SD [95 % CI] % | stride start "
         "\\|error\\| median / p95 ms | signed: median; mean ± SD [95 % CI] ms | missed / strikes | extra | acquire s "
         "median / max | key-frame order errors |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::pair<std::string, std::string>> unscored;
  auto row = [&](const std::string& name, const json& f) {
    out << "| " << name << " | " << f["trials"] << " | " << f["strides"] << " | " << fixed(f["phase_rmse_pct"], 2)
        << " | " << sampleCell(f["stride_phase_rmse_pct"], 2) << " | " << fixed(f["stride_start_median_ms"], 1) << " / "
        << fixed(f["stride_start_p95_ms"], 1) << " | " << fixed(f["stride_start_bias_ms"], 1) << "; "
        << sampleCell(f["stride_start_signed_ms"], 1) << " | " << f["missed"] << " / " << f["strikes"] << " | "
        << f["extra"] << " | " << fixed(f["acquire_median_s"], 2) << " / " << fixed(f["acquire_max_s"], 2) << " | "
        << f["keyframe_order_errors"] << " |\n";
  };
  for (const auto& w : run["walkers"]) {
    const json& f = w["truths"][truth];
    if (f.value("scored", false)) row(w["id"].get<std::string>(), f);
    else unscored.emplace_back(w["id"].get<std::string>(), f.value("reason", std::string("unscored")));
  }
  const json& pooled = run["pooled"][truth];
  if (pooled.value("scored", false)) row("**pooled (" + std::to_string(pooled.value("walkers", 0)) + " walkers)**", pooled);
  if (!unscored.empty()) {
    out << "\nUnscored: ";
    for (std::size_t i = 0; i < unscored.size(); ++i)
      out << (i ? "; " : "") << unscored[i].first << " (" << unscored[i].second << ")";
    out << ".\n";
  }
}

// ---- comparison with committed figures ---------------------------------------------------------

int compare(const json& now, const json& committed, std::ostream& out) {
  int checked = 0;
  std::vector<std::string> worse;
  std::map<std::string, const json*> old_runs;
  // Pointers into `committed` itself (json::value() would return a copy that dies at the loop's end).
  for (const auto& r : committed["runs"]) old_runs[r["name"].get<std::string>()] = &r;
  for (const auto& r : now["runs"]) {
    const auto it = old_runs.find(r["name"].get<std::string>());
    if (it == old_runs.end()) continue;
    std::map<std::string, const json*> old_walkers;
    for (const auto& w : (*it->second)["walkers"]) old_walkers[w["id"].get<std::string>()] = &w["truths"];
    auto check = [&](const std::string& who, const json& a, const json& b) {
      for (const char* truth : kTruths) {
        if (!b.contains(truth) || !b[truth].value("scored", false)) continue;
        const std::string where = r["name"].get<std::string>() + " / " + who + " / " + truth;
        if (!a.contains(truth) || !a[truth].value("scored", false)) {
          worse.push_back(where + ": scored before, unscored now (" +
                          (a.contains(truth) ? a[truth].value("reason", std::string()) : std::string("not run")) + ")");
          continue;
        }
        for (const Tolerance& tol : kTolerances) {
          const json x = a[truth].value(tol.field, json());
          const json y = b[truth].value(tol.field, json());
          if (!y.is_number()) continue;
          ++checked;
          if (!x.is_number() || x.get<double>() > y.get<double>() + tol.allowed + 1e-9) {
            std::ostringstream s;
            s << where << ": " << tol.field << " " << (x.is_number() ? fixed(x, 3) : std::string("none")) << ", committed "
              << fixed(y, 3) << " (tolerance +" << tol.allowed << ")";
            worse.push_back(s.str());
          }
        }
      }
    };
    for (const auto& w : r["walkers"]) {
      const auto ow = old_walkers.find(w["id"].get<std::string>());
      if (ow != old_walkers.end()) check(w["id"].get<std::string>(), w["truths"], *ow->second);
    }
    check("pooled", r["pooled"], (*it->second)["pooled"]);
  }
  out << "\nCompared with the committed figures: " << checked << " checked, " << worse.size()
      << " worse than their tolerance.\n";
  for (const auto& w : worse) out << "- worse: " << w << "\n";
  return worse.empty() && checked > 0 ? 0 : 1;
}

// The runs this call does: the tuning run, or the splits' runs (all, or those --run names).
std::vector<Run> suiteRunsToDo(const SuiteOptions& o, const Splits& splits) {
  std::vector<Run> runs;
  if (o.tuning) {
    Run r;
    r.name = "tuning: leave one tuning walker out (models of the other tuning walkers only)";
    r.leave_one_out = true;
    runs.push_back(r);
    return runs;
  }
  for (const Run& r : splits.runs)
    if (o.runs.empty() || std::find(o.runs.begin(), o.runs.end(), r.name) != o.runs.end()) runs.push_back(r);
  for (const std::string& name : o.runs)
    if (std::none_of(runs.begin(), runs.end(), [&](const Run& r) { return r.name == name; }))
      throw std::runtime_error(o.splits + ": no run named '" + name + "'");
  return runs;
}

// A model trained on the walkers' trials, or null with `problem` saying why not.
std::shared_ptr<const analysis::OnlineModel> suiteTrain(const std::vector<const Walker*>& walkers, const Run& run,
                                                        const SuiteOptions& o, std::string& problem) {
  std::vector<std::string> files;
  for (const Walker* w : walkers)
    for (const auto& t : w->trials) files.push_back(t);
  try {
    return analysis::OnlineModel::fromActionModel(trainOnRecordings(files, nullptr, run.variant), o.calibration);
  } catch (const std::exception& e) {
    problem = std::string("training failed: ") + e.what();
    return std::shared_ptr<const analysis::OnlineModel>();
  }
}

// One run's pooled tallies (per truth) and foot-event detectors.
struct SuiteRunTallies {
  std::map<std::string, Tally> pooled;
  std::map<std::string, int> pooled_walkers;
  std::map<std::string, EventTally> detectors;
};

// One walker's trials scored with `model` (null: every trial unscored with `problem`): its JSON row,
// its tallies merged into the run's pool where scored.
json suiteScoreWalker(const Walker& w, const std::shared_ptr<const analysis::OnlineModel>& model,
                      const std::string& problem, const Splits& splits, TrialCache& cache, SuiteRunTallies& run) {
  std::map<std::string, Tally> tallies;
  json trials = json::array();
  for (const std::string& path : w.trials) {
    const Trial& trial = cache.get(path);
    json tj;
    std::string error = trial.error;
    if (error.empty() && model) {
      try {
        tj = evaluateRecording(model, *trial.recording, trial.truth, nullptr);
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    if (!model && error.empty()) error = problem;
    const std::string name = relative(path, splits);
    for (const char* truth : kTruths) {
      if (!error.empty()) tallies[truth].add({{"scored", false}, {"unscored_reason", error}}, name);
      else if (tj["by_truth"].contains(truth)) tallies[truth].add(tj["by_truth"][truth], name);
      else tallies[truth].add({{"scored", false}, {"unscored_reason", "no annotated right foot strikes"}}, name);
    }
    if (error.empty())
      for (const auto& [detector, d] : tj["detectors"].items())
        run.detectors[detector + " vs " + d["truth"].get<std::string>()].add(d);
    trials.push_back(name);
  }
  json wj = {{"id", w.id}, {"source", w.source}, {"trials", trials}, {"truths", json::object()}};
  for (const char* truth : kTruths) {
    wj["truths"][truth] = tallyJson(tallies[truth], splits.min_strides, model ? std::string() : problem);
    if (wj["truths"][truth]["scored"].get<bool>()) {
      run.pooled[truth].merge(tallies[truth]);
      ++run.pooled_walkers[truth];
    }
  }
  return wj;
}

// One run: its models (one per held-out walker for leave one out, one per run for cross-source), each
// scored walker's row and the pooled figures.
json suiteRun(const Run& run, const SuiteOptions& o, const Splits& splits, TrialCache& cache,
              std::map<std::string, EventTally>& detectors, std::ostream& log) {
  json rj = {{"name", run.name}, {"variant", run.variant}, {"walkers", json::array()}};
  SuiteRunTallies tallies;
  std::shared_ptr<const analysis::OnlineModel> shared_model;
  std::string shared_problem;
  if (!run.leave_one_out) {
    std::vector<const Walker*> training;
    for (const Walker& w : splits.walkers)
      if (w.train && run.train_sources.count(w.source)) training.push_back(&w);
    shared_model = suiteTrain(training, run, o, shared_problem);
    json ids = json::array();
    for (const Walker* w : training) ids.push_back(w->id);
    rj["trained_on"] = ids;
  }
  for (const Walker& w : splits.walkers) {
    const bool scored_here = o.tuning ? w.tuning
                                      : !w.tuning && (run.leave_one_out || run.score_sources.count(w.source) > 0);
    if (!scored_here) continue;
    log << "suite: " << run.name << ": " << w.id << "\n";
    std::shared_ptr<const analysis::OnlineModel> model = shared_model;
    std::string problem = shared_problem;
    if (run.leave_one_out) {
      std::vector<const Walker*> training;
      for (const Walker& other : splits.walkers)
        if (other.id != w.id && other.train && (!o.tuning || other.tuning)) training.push_back(&other);
      model = suiteTrain(training, run, o, problem);
    }
    rj["walkers"].push_back(suiteScoreWalker(w, model, problem, splits, cache, tallies));
  }
  rj["pooled"] = json::object();
  for (const char* truth : kTruths) {
    json p = tallyJson(tallies.pooled[truth], 1, tallies.pooled_walkers[truth] ? std::string() : "no walker scored");
    p["walkers"] = tallies.pooled_walkers[truth];
    rj["pooled"][truth] = p;
  }
  detectors = std::move(tallies.detectors);
  return rj;
}

json suiteErrorSummary(const std::vector<double>& ms) {
  std::vector<double> magnitude;
  for (double e : ms) magnitude.push_back(std::fabs(e));
  json j = {{"n", static_cast<int>(ms.size())}};
  if (!ms.empty()) {
    j["median_abs_ms"] = SampleStatistics::median(magnitude);
    j["p95_abs_ms"] = SampleStatistics::percentile(magnitude, 0.95);
    j["bias_ms"] = SampleStatistics::median(ms);
    j["signed_ms"] = sampleJson(ms);
  }
  return j;
}

// The kinematic truth against every annotated file in the splits (all walkers, every encoding):
// {"files": [...], "all": summary, <landmark>: summary}.
json suiteTruthValidation(const Splits& splits, TrialCache& cache) {
  json validation = json::array();
  std::map<std::string, std::vector<double>> by_landmark;
  std::vector<double> all_ms;
  for (const Walker& w : splits.walkers) {
    std::vector<std::string> files = w.trials;
    files.insert(files.end(), w.other_encodings.begin(), w.other_encodings.end());
    for (const std::string& path : files) {
      const Trial& trial = cache.get(path);
      if (!trial.error.empty() || (trial.truth.annotated_strikes[0].empty() && trial.truth.annotated_strikes[1].empty()))
        continue;
      json check = truthCheck(trial.truth);
      json v = {{"walker", w.id}, {"trial", relative(path, splits)}};
      if (!trial.truth.kinematic_problem.empty()) v["kinematic_problem"] = trial.truth.kinematic_problem;
      if (!check.is_null()) {
        v["check"] = check;
        for (const auto& [side, s] : check["sides"].items())
          for (double e : s["errors_ms"]) {
            by_landmark[s["landmark"].get<std::string>()].push_back(e);
            all_ms.push_back(e);
          }
      }
      validation.push_back(v);
    }
  }
  json out = {{"files", validation}, {"all", suiteErrorSummary(all_ms)}};
  for (const auto& [landmark, ms] : by_landmark) out[landmark] = suiteErrorSummary(ms);
  return out;
}

void suitePrintRuns(std::ostream& out, const json& report, const SuiteOptions& o) {
  for (const auto& r : report["runs"]) {
    out << "\n### " << r["name"].get<std::string>() << " (" << r["variant"].get<std::string>() << "-body model";
    if (r.contains("trained_on")) {
      out << " of";
      for (const auto& id : r["trained_on"]) out << " " << id.get<std::string>();
    } else {
      out << (o.tuning ? " of the other tuning walkers" : " of every other walker");
    }
    out << ")\n";
    for (const char* truth : kTruths) printTable(out, r, truth);
  }
}

void suitePrintTruthValidation(std::ostream& out, const json& tv) {
  out << "\n### The kinematic truth against the annotations (every annotated file)\n\n"
         "| walker | trial | strikes | matched | \\|error\\| median / p95 ms | bias ms | worst, share of a stride | flag |\n"
         "|---|---|---|---|---|---|---|---|\n";
  for (const auto& v : tv["files"]) {
    if (!v.contains("check")) {
      out << "| " << v["walker"].get<std::string>() << " | " << v["trial"].get<std::string>() << " | | | | | | "
          << v.value("kinematic_problem", std::string("no kinematic truth")) << " |\n";
      continue;
    }
    const json& c = v["check"];
    out << "| " << v["walker"].get<std::string>() << " | " << v["trial"].get<std::string>() << " | "
        << c["annotated_strikes"] << " | " << c["matched"] << " | " << fixed(c["median_abs_ms"], 1) << " / "
        << fixed(c["p95_abs_ms"], 1) << " | " << fixed(c["bias_ms"], 1) << " | " << fixed(c["worst_share_of_stride"], 3)
        << " | " << (c.value("flagged", false) ? "**flagged**: " + c.value("flag", std::string()) : std::string()) << " |\n";
  }
  out << "\n| landmark | strikes | \\|error\\| median / p95 ms | bias (median) ms | signed mean ± SD [95 % CI] ms |\n"
         "|---|---|---|---|---|\n";
  for (const char* key : {"heel", "ankle", "all"}) {
    if (!tv.contains(key)) continue;
    const json& s = tv[key];
    out << "| " << key << " | " << s["n"] << " | " << fixed(s.value("median_abs_ms", json()), 1) << " / "
        << fixed(s.value("p95_abs_ms", json()), 1) << " | " << fixed(s.value("bias_ms", json()), 1) << " | "
        << sampleCell(s.value("signed_ms", json()), 1) << " |\n";
  }
}

void suitePrintDetectors(std::ostream& out, const json& report) {
  const json& dj = report["detectors"];
  if (dj.empty()) return;
  out << "\n### The tracker's foot events (" << report.value("detectors_run", std::string())
      << ", the walkers it scores)\n\n| event | truth events | matched | missed | extra | \\|error\\| median / p95 ms | "
         "bias (median) ms | signed mean ± SD [95 % CI] ms |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, d] : dj.items())
    out << "| " << name << " | " << d["truth_events"] << " | " << d["matched"] << " | " << d["missed"] << " | "
        << d["extra"] << " | " << fixed(d.value("median_abs_ms", json()), 1) << " / " << fixed(d.value("p95_abs_ms", json()), 1)
        << " | " << fixed(d.value("bias_ms", json()), 1) << " | " << sampleCell(d.value("signed_ms", json()), 1) << " |\n";
}

json suiteReadCommitted(const std::string& path) {
  json committed = suiteReadJson(path);
  if (!committed.is_object() || !committed.contains("runs") || !committed["runs"].is_array())
    throw std::runtime_error(path + ": expected the JSON of --suite-json (an object with \"runs\")");
  return committed;
}

}  // namespace

int runAccuracySuite(const SuiteOptions& o, std::ostream& out, std::ostream& log) {
  Splits splits = readSplits(o.splits);
  // Tuning walkers' lab files hold one annotated stride each: for calibration every stride counts.
  if (o.tuning) splits.min_strides = 1;
  const std::vector<Run> runs = suiteRunsToDo(o, splits);
  TrialCache cache;
  json report = {{"splits", relative(o.splits, splits) + " (" + o.splits + ")"}, {"min_strides", splits.min_strides}};
  report["runs"] = json::array();
  std::map<std::string, EventTally> detectors;  // "<kind> <foot> vs <truth>", from the first leave-one-out run
  bool detectors_done = false;
  for (const Run& run : runs) {
    std::map<std::string, EventTally> run_detectors;
    report["runs"].push_back(suiteRun(run, o, splits, cache, run_detectors, log));
    if (run.leave_one_out && !detectors_done) {
      detectors = run_detectors;
      detectors_done = true;
      report["detectors_run"] = run.name;
    }
  }
  report["truth_validation"] = suiteTruthValidation(splits, cache);
  json dj = json::object();
  for (const auto& [name, t] : detectors) dj[name] = t.toJson();
  report["detectors"] = dj;

  out << "Command: `" << o.command << "`\n\nProtocol: `" << o.splits
      << "` (walkers, tuning walkers, at least " << splits.min_strides
      << " strides per walker and truth). Every frame from the first lock is scored; acquire is reported apart.\n";
  suitePrintRuns(out, report, o);
  suitePrintTruthValidation(out, report["truth_validation"]);
  suitePrintDetectors(out, report);

  if (!o.json_out.empty()) {
    std::ofstream f(o.json_out);
    if (!f) throw std::runtime_error(o.json_out + ": cannot open for writing");
    f << report.dump(1) << "\n";
  }
  if (o.against.empty()) return 0;
  return compare(report, suiteReadCommitted(o.against), out);
}

}  // namespace aspace::cli
