// `aspace compat DIR... [--markdown] [--out FILE] [--model MODEL] [--sources SOURCES.md]`: the
// compatibility table of every recording under DIR (docs/compatibility.md is its output for data/):
// lab and activity (from SOURCES.md beside the recordings), format, marker set chosen, joints
// resolved, posture variant, strides found, whether the recording contributes strides to one
// pooled `train` of every walking recording, and whether it is tracked by `evaluate` with the
// CMU 07+35 model (trained in-process from DIR/amc/cmu/{07,35}_*.amc unless --model is given; a
// full-body model carrying its lower-body twin, so each recording gets the variant its labels give).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Command.h"
#include "TrainingJob.h"
#include "TrialEvaluation.h"
#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/ReaderRegistry.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/TrialAnalyser.h"
#include "aspace/model/ModelFile.h"

namespace aspace::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CompatOptions {
  std::vector<std::string> dirs;
  bool markdown = false;
  std::string out;
  std::string model;
  std::string sources;
};

struct Source {
  std::string lab;
  std::string activity;
};

std::string lowerOf(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// data/SOURCES.md: "### `path`" then "- lab / dataset: ..." and "- activity: ..." lines.
std::map<std::string, Source> readSources(const std::string& path) {
  std::map<std::string, Source> out;
  std::ifstream in(path);
  std::string line, current;
  while (std::getline(in, line)) {
    if (line.starts_with("### `")) {
      const auto end = line.find('`', 5);
      current = end == std::string::npos ? std::string() : line.substr(5, end - 5);
      if (!current.empty()) out[current];
    } else if (!current.empty() && line.starts_with("- lab / dataset: ")) {
      out[current].lab = line.substr(17);
    } else if (!current.empty() && line.starts_with("- activity: ")) {
      out[current].activity = line.substr(12);
    }
  }
  return out;
}

// The lab column: the dataset name up to its first ':' or ';' (the rest is detail).
std::string shortLab(std::string lab) {
  const auto cut = lab.find_first_of(":;(,");
  if (cut != std::string::npos) lab = lab.substr(0, cut);
  while (!lab.empty() && (lab.back() == ' ' || lab.back() == ',')) lab.pop_back();
  return lab.empty() ? "-" : lab;
}

// The denominator of the targets: the activity in SOURCES.md mentions walking ("walking",
// "treadmill walking", "stands, then walks", "Start Walk Stop"); "same recording as X" / "same
// trial as X" takes X's activity (X named by its file stem); "not walking-specific" is not walking.
bool isWalking(const std::string& activity, const std::map<std::string, Source>& sources) {
  const std::string a = lowerOf(activity);
  for (const char* same : {"same recording as ", "same trial as "})
    if (a.starts_with(same)) {
      const std::string other = a.substr(std::string(same).size());
      for (const auto& [path, src] : sources) {
        const std::string p = lowerOf(path);
        if ((p.find("/" + other + ".") != std::string::npos || p.find("/" + other + "/") != std::string::npos) &&
            !lowerOf(src.activity).starts_with("same "))
          return isWalking(src.activity, sources);
      }
    }
  return a.find("walk") != std::string::npos && a.find("not walk") == std::string::npos;
}

std::vector<std::string> recordingsUnder(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; it != end; it.increment(ec)) {
    if (ec) break;
    if (!it->is_regular_file(ec)) continue;
    if (acquisition::ReaderRegistry::byExtension(it->path().string())) files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string relative(const std::string& file, const std::string& dir) {
  const std::string r = fs::path(file).lexically_relative(dir).generic_string();
  return r.empty() || r.starts_with("..") ? file : r;
}

struct Row {
  std::string file;  ///< relative to its DIR
  std::string path;  ///< as opened
  std::string subject;
  bool split = false;
  Source source;
  bool walking = false;
  std::string format;
  std::string error;  ///< unreadable
  std::string marker_set = "none";
  int joints = 0;
  std::string variant = "-";
  int postures_valid = 0;
  int strides = 0;
  std::string stride_source;
  bool trains = false;
  std::string train_note;
  bool evaluates = false;
  std::string evaluate_note;
};

std::string cell(std::string s) {
  for (char& c : s)
    if (c == '|' || c == '\n') c = ' ';
  return s;
}

// A file no reader accepts: its row says why (the reader's message without the file name).
Row compatUnreadableRow(const std::string& rel, const std::string& path, const Source& src, bool walking,
                        const std::exception& e) {
  Row r;
  r.file = rel, r.path = path, r.source = src, r.walking = walking;
  r.format = fs::path(path).extension().string().substr(1);
  r.error = e.what();
  const auto colon = r.error.find(": ");
  if (colon != std::string::npos && r.error.starts_with(path)) r.error = r.error.substr(colon + 2);
  return r;
}

// One subject of a readable file: what `inspect` finds with no user file.
Row compatSubjectRow(const std::string& rel, const std::string& path, const Source& src, bool walking,
                     const acquisition::Recording& rec, bool split) {
  Row r;
  r.file = rel, r.path = path, r.source = src, r.walking = walking;
  r.subject = rec.subject, r.split = split, r.format = rec.format;
  analysis::TrialAnalyser::Options ao;
  ao.declared_up_axis = rec.declared_up_axis;
  ao.label_kind = rec.labelKind();
  const auto a = analysis::TrialAnalyser(ao).analyse(rec.markers, rec.timeOfRow(0), acquisition::footStrikeTimes(rec, true));
  if (a.marker_set.set) {
    r.marker_set = a.marker_set.set->name();
    r.joints = a.marker_set.resolved;
  }
  if (a.variant) r.variant = std::string(analysis::BodyModel::variantName(*a.variant));
  r.postures_valid = a.postures.validCount();
  if (a.variant && r.postures_valid == 0) r.variant += " (no valid frame)";
  r.strides = static_cast<int>(a.strides.size());
  if (!a.strides.empty()) r.stride_source = a.strides.front().source;
  return r;
}

// Every recording under the folders, a row per subject; the walking ones' paths in `walking_files`.
std::vector<Row> compatRows(const CompatOptions& o, std::vector<std::string>& walking_files) {
  std::vector<Row> rows;
  for (const std::string& dir : o.dirs) {
    const std::string sources_path = o.sources.empty() ? (fs::path(dir) / "SOURCES.md").string() : o.sources;
    const auto sources = readSources(sources_path);
    for (const std::string& path : recordingsUnder(dir)) {
      const std::string rel = relative(path, dir);
      const auto it = sources.find(rel);
      const Source src = it == sources.end() ? Source{"-", "-"} : it->second;
      const bool walking = isWalking(src.activity, sources);
      std::vector<acquisition::Recording> parts;
      try {
        parts = acquisition::readSubjects(path);
      } catch (const std::exception& e) {
        rows.push_back(compatUnreadableRow(rel, path, src, walking, e));
        continue;
      }
      if (walking) walking_files.push_back(path);
      for (const auto& rec : parts) rows.push_back(compatSubjectRow(rel, path, src, walking, rec, parts.size() > 1));
    }
  }
  return rows;
}

// One pooled train of every walking recording: which of them contribute strides. Returns its summary.
std::string compatPooledTrain(const std::vector<std::string>& walking_files, std::vector<Row>& rows) {
  try {
    TrainingOptions to;
    to.lowerBodyTwin = false;
    const TrainingResult pooled = trainFromFiles(walking_files, to);
    char b[160];
    std::snprintf(b, sizeof b, "%s model, %d strides from %zu files, m = %d, %d key-frames", pooled.model.variant.c_str(),
                  pooled.model.stridesUsed, pooled.model.files.size(), pooled.model.m, pooled.model.keyFrameCount());
    for (const TrialReport& t : pooled.trials)
      for (Row& r : rows)
        if (r.path == t.file && (t.subject.empty() || t.subject == r.subject)) {
          r.trains = t.usable;
          r.train_note = t.usable ? "" : t.error;
        }
    return b;
  } catch (const JobError& e) {
    return std::string("failed: ") + e.what();
  }
}

// The model to evaluate with: --model, or the CMU 07+35 model (full body with its lower-body twin).
analysis::ActionModel compatEvaluationModel(const CompatOptions& o, std::string& note) {
  if (!o.model.empty()) {
    note = "the model " + o.model;
    return model::ModelFile::load(o.model);
  }
  std::vector<std::string> cmu;
  for (const std::string& dir : o.dirs)
    for (const std::string& f : recordingsUnder(dir)) {
      const std::string stem = fs::path(f).filename().string();
      if (relative(f, dir).starts_with("amc/cmu/") && (stem.starts_with("07_") || stem.starts_with("35_")))
        cmu.push_back(f);
    }
  TrainingOptions to;
  to.variant = "full";
  analysis::ActionModel model = trainFromFiles(cmu, to).model;  // JobError -> main prints it
  note = "the CMU 07+35 model (trained in-process on the " + std::to_string(cmu.size()) +
         " walks of amc/cmu/07_*.amc and 35_*.amc: full body, carrying its lower-body twin)";
  return model;
}

// Tracked: the tracker acquired the gait phase at some frame (valid postures alone are not enough).
void compatEvaluate(const std::shared_ptr<const analysis::OnlineModel>& online, std::vector<Row>& rows) {
  for (Row& r : rows) {
    if (!r.error.empty()) continue;
    try {
      acquisition::ReadOptions read;
      read.subject = r.split ? r.subject : std::string();
      const TrackerRun run = runTracker(online, acquisition::readSubjects(r.path, read).front());
      r.evaluates = run.track.acquired_s >= 0;
      r.evaluate_note = r.evaluates ? run.variant : "tracking never acquired";
    } catch (const std::exception& e) {
      r.evaluate_note = e.what();
    }
  }
}

void compatPrintHeading(std::ostream& md, const CompatOptions& o, const std::string& pooled_note,
                        const std::string& model_note) {
  md << "# Compatibility: every recording in " << (o.dirs.size() == 1 ? o.dirs[0] + "/" : std::string("the given folders"))
     << "\n\n"
     << "Generated by `aspace compat " << (o.dirs.size() == 1 ? o.dirs[0] : std::string("DIR...")) << " --markdown`"
     << " (do not edit: `CompatCommand.TableMatchesDocs` regenerates it and compares). Lab and activity come from "
        "SOURCES.md; *walking*: the activity there mentions walking (\"same recording as\" another file takes that file's activity). "
        "*Marker set*, *joints* (of 15) and *variant* are what `inspect` finds with no user file (a body resolves "
        "when the variant gives at least one valid posture); *strides* are cut from the file's foot-strike events "
        "or detected. *Trains*: the recording contributes strides to one pooled `train` of every walking recording ("
     << pooled_note << "). *Evaluates*: `evaluate` tracks it with " << model_note
     << ", in the variant shown (tracked: the phase tracker acquires the gait phase at some frame).\n\n";
  md << "| recording | lab | format | walking | marker set | joints | variant | strides | trains | evaluates |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
}

void compatPrintRow(std::ostream& md, const Row& r) {
  md << "| " << cell(r.file + (r.split ? " [" + r.subject + "]" : "")) << " | " << cell(shortLab(r.source.lab)) << " | "
     << r.format << " | " << (r.walking ? "yes" : "no") << " | ";
  if (!r.error.empty()) {
    md << "unreadable: " << cell(r.error) << " | 0 | - | 0 | " << (r.walking ? "no" : "-") << " | no |\n";
  } else {
    md << r.marker_set << " | " << r.joints << " | " << r.variant << " | " << r.strides
       << (r.stride_source.empty() ? "" : " (" + r.stride_source + ")") << " | "
       << (!r.walking ? "-" : r.trains ? "yes" : "no") << " | "
       << (r.evaluates ? "yes (" + r.evaluate_note + ")" : "no") << " |\n";
  }
}

// The walking recordings' shares (body, trains, evaluates, all three) and those short of all three.
void compatPrintSummary(std::ostream& md, const std::vector<Row>& rows) {
  int walking = 0, resolve = 0, trains = 0, evaluates = 0, all = 0;
  std::vector<std::string> failing;
  for (const Row& r : rows) {
    if (!r.walking) continue;
    ++walking;
    const bool body = r.error.empty() && r.variant != "-" && r.postures_valid > 0;
    resolve += body;
    trains += r.trains;
    evaluates += r.evaluates;
    all += body && r.trains && r.evaluates;
    if (!(body && r.trains && r.evaluates))
      failing.push_back(r.file + (r.split ? " [" + r.subject + "]" : "") + ": " +
                        (!r.error.empty() ? "unreadable: " + r.error
                         : !body          ? "no body (marker set " + r.marker_set + ", " + std::to_string(r.joints) + " joints)"
                         : !r.trains      ? "no strides for the pooled train: " + r.train_note
                                          : "not evaluated: " + r.evaluate_note));
  }
  auto pct = [&](int n) {
    char b[32];
    std::snprintf(b, sizeof b, "%d of %d (%.1f %%)", n, walking, walking ? 100.0 * n / walking : 0.0);
    return std::string(b);
  };
  md << "\nWalking recordings: " << walking << ". Resolve a body: " << pct(resolve) << ". Contribute strides to the pooled train: "
     << pct(trains) << ". Evaluate: " << pct(evaluates) << ". **All three, with no user file: " << pct(all) << ".**\n";
  if (!failing.empty()) {
    md << "\nWalking recordings that do not (yet) do all three:\n\n";
    for (const auto& f : failing) md << "- " << cell(f) << "\n";
  }
}

int runCompat(const CompatOptions& o) {
  std::vector<std::string> walking_files;
  std::vector<Row> rows = compatRows(o, walking_files);
  const std::string pooled_note = compatPooledTrain(walking_files, rows);
  std::string model_note;
  const analysis::ActionModel model = compatEvaluationModel(o, model_note);
  compatEvaluate(analysis::OnlineModel::fromActionModel(model), rows);

  std::ostringstream md;
  compatPrintHeading(md, o, pooled_note, model_note);
  for (const Row& r : rows) compatPrintRow(md, r);
  compatPrintSummary(md, rows);
  const std::string text = md.str();
  if (!o.out.empty()) {
    std::ofstream out(o.out);
    if (!(out << text)) throw std::runtime_error(o.out + ": cannot write");
  }
  if (o.markdown || o.out.empty()) std::cout << text;
  return 0;
}

}  // namespace

ASPACE_REGISTER_COMMAND(compat, "compat", "Compatibility table of every recording under folders (docs/compatibility.md)",
                        [](CLI::App& sub) -> std::function<int()> {
                          auto o = std::make_shared<CompatOptions>();
                          sub.add_option("DIR", o->dirs, "Folders of recordings (with a SOURCES.md)")->required();
                          sub.add_flag("--markdown", o->markdown, "Print the Markdown table (the default output)");
                          sub.add_option("--out,-o", o->out, "Also write the table to this file");
                          sub.add_option("--model", o->model, "Model to evaluate with (default: CMU 07+35 trained in-process)");
                          sub.add_option("--sources", o->sources, "SOURCES.md to read labs and activities from");
                          return [o] { return runCompat(*o); };
                        });

}  // namespace aspace::cli
