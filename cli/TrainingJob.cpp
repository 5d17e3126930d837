#include "TrainingJob.h"

#include "aspace/analysis/SampleStatistics.h"

#include "aspace/analysis/StrikePhaseEstimator.h"

#include <algorithm>
#include <cctype>
#include <optional>

#include "MarkerSetOption.h"
#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/KeyFramePresenceRule.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/SplitMix64.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace aspace::cli {
namespace {

using analysis::PostureVariant;

struct Analysed {
  TrialReport report;
  analysis::TrialAnalysis analysis;
  double t0 = 0;  ///< file time of posture row 0
  std::vector<ClinicalStride> clinical;  ///< one per stride when asked for
};

Analysed analyseRecording(const acquisition::Recording& rec, const analysis::MarkerSet* set, bool split, bool clinical,
                          const std::string& file, const std::map<std::string, std::string>& walkers) {
  Analysed out;
  out.report.file = rec.file;
  out.report.subject = split ? rec.subject : std::string();
  out.report.walker = walkerOfTrial(file, rec.subject, walkers, out.report.walkerSource);
  out.report.rateHz = rec.rate();
  out.report.warnings = rec.warnings;
  analysis::TrialAnalyser::Options o;
  o.marker_set = set;
  o.declared_up_axis = rec.declared_up_axis;
  o.label_kind = rec.labelKind();
  out.t0 = rec.timeOfRow(0);
  // The file's right foot strikes, as inspect and evaluate read them (GaitEvents: C3D EVENT
  // "Foot Strike"/"Right" in any case and padding, and Motion Analysis RHS header events).
  const std::vector<double> strikes = acquisition::footStrikeTimes(rec, true);
  out.analysis = analysis::TrialAnalyser(o).analyse(rec.markers, out.t0, strikes);
  const auto& a = out.analysis;
  for (const auto& w : a.warnings) out.report.warnings.push_back(w);
  if (!a.marker_set.set) {
    out.report.error = "no marker set: none of the presets resolves the pelvis from its " +
                       std::to_string(rec.markers.markerCount()) +
                       " labels; write a marker-set file (aspace marker-set suggest FILE --out SET.json) and give it "
                       "with --marker-set";
    return out;
  }
  out.report.markerSet = a.marker_set.set->name();
  out.report.jointsResolved = a.marker_set.resolved;
  if (!a.variant) {
    std::string missing;
    for (analysis::Joint j : a.marker_set.binding.missingJoints())
      missing += (missing.empty() ? "" : ", ") + std::string(analysis::jointName(analysis::index(j)));
    out.report.error = "no posture: marker set " + out.report.markerSet + " resolves " +
                       std::to_string(a.marker_set.resolved) +
                       " joints but never all 7 lower-body joints (pelvis, hips, knees, ankles) in one frame" +
                       (missing.empty() ? std::string() : " (missing: " + missing + ")");
    return out;
  }
  out.report.variant = std::string(analysis::BodyModel::variantName(*a.variant));
  out.report.frames = a.postures.frameCount();
  out.report.strides = static_cast<int>(a.strides.size());
  out.report.strideSource = a.strides.empty() ? "" : a.strides.front().source;
  if (a.strides.empty()) {
    out.report.error = "no stride: fewer than two right foot strikes " +
                       std::string(strikes.size() >= 2 ? "0.5-2.5 s apart in the file's events"
                                                       : "detected in " + std::to_string(a.postures.frameCount()) +
                                                             " frames at 30 Hz");
    return out;
  }
  out.report.usable = true;
  if (clinical) out.clinical = clinicalStrides(rec, out.analysis, out.t0);
  return out;
}

std::vector<Analysed> analyseFile(const std::string& file, const analysis::MarkerSet* set,
                                  const acquisition::ReadOptions& read, bool clinical,
                                  const std::map<std::string, std::string>& walkers) {
  std::vector<acquisition::Recording> recs;
  try {
    recs = acquisition::readSubjects(file, read);
  } catch (const std::exception& e) {
    Analysed out;
    out.report.file = file;
    out.report.error = std::string("unreadable: ") + e.what();
    out.report.walker = walkerOfTrial(file, "", walkers, out.report.walkerSource);
    return {std::move(out)};
  }
  std::vector<Analysed> out;
  for (const auto& r : recs)
    out.push_back(analyseRecording(r, set, recs.size() > 1 || !read.subject.empty(), clinical, file, walkers));
  return out;
}

}  // namespace

std::string walkerOfTrial(const std::string& file, const std::string& subject,
                          const std::map<std::string, std::string>& walkers, std::string& source) {
  source.clear();
  if (const auto it = walkers.find(file); it != walkers.end()) {
    source = "option";
    return it->second;
  }
  const auto isSpace = [](unsigned char c) { return std::isspace(c) != 0; };
  std::string name = subject;
  name.erase(name.begin(), std::find_if_not(name.begin(), name.end(), isSpace));
  name.erase(std::find_if_not(name.rbegin(), name.rend(), isSpace).base(), name.end());
  if (!name.empty()) {
    source = "subject";
    return name;
  }
  // CMU: "07_01.amc" is subject 7's trial 1; the subject keeps its two digits ("cmu-07") as in data/splits.json.
  const std::string base = file.substr(file.find_last_of("/\\") == std::string::npos ? 0 : file.find_last_of("/\\") + 1);
  const std::size_t us = base.find('_'), dot = base.find('.');
  const auto digits = [&base](std::size_t from, std::size_t to) {
    return to > from && std::all_of(base.begin() + static_cast<std::ptrdiff_t>(from), base.begin() + static_cast<std::ptrdiff_t>(to),
                                    [](unsigned char c) { return std::isdigit(c) != 0; });
  };
  if (us != std::string::npos && dot != std::string::npos && us < dot && digits(0, us) && digits(us + 1, dot) &&
      dot + 1 < base.size() && base.find('.', dot + 1) == std::string::npos) {
    source = "cmu file name";
    return "cmu-" + base.substr(0, us);
  }
  return {};
}

std::vector<std::string> postureNames(PostureVariant variant) {
  std::vector<std::string> names;
  for (int i = 0; i < analysis::BodyModel::postureSize(variant); ++i)
    names.push_back(analysis::BodyModel::entryName(variant, i));
  return names;
}

std::string variantTag(PostureVariant variant) { return std::string(analysis::BodyModel::variantTag(variant)); }

namespace {

// --variant (or the comparison's forced variant); none: decided from the trials.
std::optional<PostureVariant> tjWantedVariant(const TrialOptions& options, const PostureVariant* forced) {
  if (forced) return *forced;
  if (options.variant.empty()) return std::nullopt;
  const auto v = analysis::BodyModel::variantFromName(options.variant);
  if (!v || options.variant != analysis::BodyModel::variantName(*v))
    throw JobError("--variant '" + options.variant + "': expected full or lower");
  return *v;
}

// Default variant: full body when every usable trial fills it (so no trial is lost), else lower.
PostureVariant tjDefaultVariant(const std::vector<Analysed>& analysed) {
  bool allFull = true, any = false;
  for (const auto& a : analysed)
    if (a.report.usable) {
      any = true;
      allFull = allFull && *a.analysis.variant == PostureVariant::FullBody;
    }
  return (any && !allFull) ? PostureVariant::LowerBody : PostureVariant::FullBody;
}

// One usable trial's strides in the layout `names` (lower ⊂ full: columns found by entry name),
// with their heel-height phases, walkers and clinical strides.
void tjAppendStrides(Analysed& a, const std::vector<std::string>& names, bool clinical, TrialStrides& out) {
  const TrialReport& r = a.report;
  const std::vector<std::string> have = postureNames(*a.analysis.variant);
  std::vector<int> columns;
  for (const auto& n : names) columns.push_back(static_cast<int>(std::find(have.begin(), have.end(), n) - have.begin()));
  const auto& p = a.analysis.postures;
  const auto& strides = a.analysis.strides;
  using analysis::StrikePhaseEstimator;
  const std::vector<double> right_peaks = StrikePhaseEstimator::strideHeelPeaks(p, a.t0, strides, true);
  const std::vector<double> left_peaks = StrikePhaseEstimator::strideHeelPeaks(p, a.t0, strides, false);
  const std::vector<double> right_troughs = StrikePhaseEstimator::strideHeelPeaks(p, a.t0, strides, true, {}, true);
  const std::vector<double> left_troughs = StrikePhaseEstimator::strideHeelPeaks(p, a.t0, strides, false, {}, true);
  for (std::size_t k = 0; k < strides.size(); ++k) {
    const auto& span = strides[k];
    const int F = span.last_frame - span.first_frame + 1;
    analysis::Stride s;
    s.source = r.subject.empty() ? r.file : r.file + "#" + r.subject;
    s.postures.resize(F, static_cast<Eigen::Index>(names.size()));
    s.valid.resize(F);
    for (int f = 0; f < F; ++f) {
      for (size_t c = 0; c < columns.size(); ++c) s.postures(f, c) = p.values(span.first_frame + f, columns[c]);
      s.valid(f) = p.valid[span.first_frame + f] != 0;
    }
    s.right_heel_peak = right_peaks[k];
    s.left_heel_peak = left_peaks[k];
    s.right_heel_trough = right_troughs[k];
    s.left_heel_trough = left_troughs[k];
    out.strides.push_back(std::move(s));
    out.walkers.push_back(r.walker);
    out.walkerSources.push_back(r.walkerSource);
    if (clinical) out.clinical.push_back(k < a.clinical.size() ? std::move(a.clinical[k]) : ClinicalStride{});
  }
}

}  // namespace

TrialStrides collectStrides(const std::vector<std::string>& files, const TrialOptions& options,
                            const Progress& progress, const PostureVariant* forced) {
  MarkerSetSelection selection;
  try {
    selection = selectMarkerSet(options.markerSet);
  } catch (const std::exception& e) {
    throw JobError(e.what());  // "--marker-set X: neither a preset ... " or "FILE: reason"
  }
  const analysis::MarkerSet* set = selection.set;
  acquisition::ReadOptions read;
  read.rate_hz = options.rateHz;
  read.subject = options.subject;
  const std::optional<PostureVariant> wanted = tjWantedVariant(options, forced);

  std::vector<Analysed> analysed;
  analysed.reserve(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    if (progress) progress("read", static_cast<int>(i), static_cast<int>(files.size()), files[i]);
    for (auto& a : analyseFile(files[i], set, read, options.clinical, options.walkers)) analysed.push_back(std::move(a));
  }
  if (progress) progress("read", static_cast<int>(files.size()), static_cast<int>(files.size()), "");

  TrialStrides out;
  out.variant = wanted ? *wanted : tjDefaultVariant(analysed);
  const std::vector<std::string> names = postureNames(out.variant);
  for (auto& a : analysed) {
    TrialReport& r = a.report;
    if (r.usable && *a.analysis.variant == PostureVariant::LowerBody && out.variant == PostureVariant::FullBody) {
      r.usable = false;
      r.error = "variant full not fillable: marker set " + r.markerSet +
                " covers the lower body only (no thorax/shoulders/elbows/wrists/head)";
    }
    if (!r.usable) out.skipped.push_back({r.file, r.error});
    else tjAppendStrides(a, names, options.clinical, out);
    out.trials.push_back(r);
  }
  return out;
}

namespace {

// Trials = distinct sources, in order: each trial's stride indices.
std::vector<std::vector<std::size_t>> tjStridesByTrial(const std::vector<analysis::Stride>& strides) {
  std::vector<std::string> trials;
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < strides.size(); ++i) {
    auto it = std::find(trials.begin(), trials.end(), strides[i].source);
    if (it == trials.end()) {
      trials.push_back(strides[i].source);
      members.emplace_back();
      it = trials.end() - 1;
    }
    members[static_cast<std::size_t>(it - trials.begin())].push_back(i);
  }
  return members;
}

// Distance of two positions on the gait cycle (percent, circular).
double tjCycleGap(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 100.0);
  return std::min(d, 100.0 - d);
}

// Matching window of each model key-frame: half the gap to its nearest neighbour (at most 50 %).
std::vector<double> tjMatchWindows(const analysis::ActionModel& model) {
  const int K = model.keyFrameCount();
  std::vector<double> window(static_cast<std::size_t>(K), 50.0);
  for (int k = 0; k < K; ++k)
    for (int j = 0; j < K; ++j)
      if (j != k)
        window[static_cast<std::size_t>(k)] = std::min(window[static_cast<std::size_t>(k)],
                                                       0.5 * tjCycleGap(model.keyFrames[k].gaitCyclePercent, model.keyFrames[j].gaitCyclePercent));
  return window;
}

// One-to-one: each model key-frame takes the nearest resampled one inside its window; its position
// (unrolled next to the model's, so an interval across 0 % stays one interval) is added to
// `positions`. Returns how many resampled key-frames matched none.
int tjMatchKeyFrames(const analysis::ActionModel& model, const analysis::ActionModel& mr, const std::vector<double>& window,
                     std::vector<std::vector<double>>& positions) {
  std::vector<char> used(static_cast<std::size_t>(mr.keyFrameCount()), 0);
  for (int k = 0; k < model.keyFrameCount(); ++k) {
    int best = -1;
    double bestGap = window[static_cast<std::size_t>(k)];
    for (int j = 0; j < mr.keyFrameCount(); ++j) {
      const double g = tjCycleGap(mr.keyFrames[j].gaitCyclePercent, model.keyFrames[k].gaitCyclePercent);
      if (!used[static_cast<std::size_t>(j)] && g < bestGap) {
        best = j;
        bestGap = g;
      }
    }
    if (best < 0) continue;
    used[static_cast<std::size_t>(best)] = 1;
    double p = mr.keyFrames[best].gaitCyclePercent;
    const double ref = model.keyFrames[k].gaitCyclePercent;
    while (p - ref > 50.0) p -= 100.0;
    while (ref - p > 50.0) p += 100.0;
    positions[static_cast<std::size_t>(k)].push_back(p);
  }
  return static_cast<int>(std::count(used.begin(), used.end(), 0));
}

}  // namespace

analysis::ActionModel::Stability modelStability(const analysis::ActionModel& model, const std::vector<analysis::Stride>& strides,
                                                const analysis::ActionModelTrainer::Options& options, int resamples,
                                                std::uint64_t seed) {
  analysis::ActionModel::Stability out;
  const int K = model.keyFrameCount();
  if (resamples <= 0 || K == 0) return out;
  const std::vector<std::vector<std::size_t>> members = tjStridesByTrial(strides);
  const std::vector<double> window = tjMatchWindows(model);
  std::vector<std::vector<double>> positions(static_cast<std::size_t>(K));
  analysis::SplitMix64 draw{seed};  // library-independent draws
  for (int r = 0; r < resamples; ++r) {
    std::vector<analysis::Stride> drawn;
    for (std::size_t t = 0; t < members.size(); ++t)
      for (std::size_t i : members[static_cast<std::size_t>(draw.below(members.size()))]) drawn.push_back(strides[i]);
    analysis::ActionModelTrainer trainer(options);
    trainer.compute(drawn);
    ++out.resamples;
    if (trainer.info() != analysis::ActionModelTrainer::Status::Ok) {
      out.m.push_back(0);
      out.keyFrameCounts.push_back(0);
      out.explainedVariance.push_back(0.0);
      continue;
    }
    const analysis::ActionModel& mr = trainer.model();
    out.m.push_back(mr.m);
    out.keyFrameCounts.push_back(mr.keyFrameCount());
    out.explainedVariance.push_back(mr.aspace().explainedVariance());
    out.unmatchedKeyFrames += tjMatchKeyFrames(model, mr, window, positions);
  }
  for (int k = 0; k < K; ++k) {
    auto& v = positions[static_cast<std::size_t>(k)];
    analysis::ActionModel::KeyFrameStability s;
    s.presence = static_cast<double>(v.size()) / out.resamples;
    if (!v.empty()) {
      s.lowPercent = analysis::SampleStatistics::percentile(v, 0.025);
      s.highPercent = analysis::SampleStatistics::percentile(v, 0.975);
    } else {
      s.lowPercent = s.highPercent = model.keyFrames[k].gaitCyclePercent;
    }
    out.keyFrames.push_back(s);
  }
  return out;
}

analysis::ActionModel applyKeyFramePresenceRule(const analysis::ActionModel& model, analysis::ActionModel::Stability stability,
                                                const std::vector<analysis::Stride>& strides,
                                                const analysis::ActionModelTrainer::Options& options, double minPresence) {
  std::vector<double> presence;
  for (const auto& k : stability.keyFrames) presence.push_back(k.presence);
  analysis::KeyFramePresenceRule rule({minPresence, options.keyFrames.minKeyFrames});
  rule.compute(presence);
  if (rule.info() != analysis::KeyFramePresenceRule::Status::Ok || presence.size() != model.keyFrames.size())
    throw JobError("--keyframe-presence " + std::to_string(minPresence) + ": expected a share in [0, 1] and one presence per key-frame");
  stability.minPresence = minPresence;
  analysis::ActionModel out = model;
  if (!rule.dropped().empty()) {
    analysis::ActionModelTrainer::Options without = options;
    without.dropKeyFrames = rule.dropped();
    analysis::ActionModelTrainer trainer(without);
    trainer.compute(strides);
    if (trainer.info() != analysis::ActionModelTrainer::Status::Ok)
      throw JobError("key-frame presence rule: retraining without " + std::to_string(rule.dropped().size()) +
                     " key-frame(s) failed: " + trainer.message());
    // Same strides and options: the detection is the model's (a mismatch would misname the dropped ones).
    if (trainer.detectedKeyFrames().size() != model.keyFrames.size())
      throw JobError("key-frame presence rule: retraining detected " + std::to_string(trainer.detectedKeyFrames().size()) +
                     " key-frames, expected the model's " + std::to_string(model.keyFrames.size()));
    out = trainer.model();
    std::vector<analysis::ActionModel::KeyFrameStability> kept;
    for (int k : rule.kept()) kept.push_back(stability.keyFrames[static_cast<std::size_t>(k)]);
    for (int d : rule.dropped()) {
      const auto& kf = model.keyFrames[static_cast<std::size_t>(d)];
      stability.dropped.push_back({d, kf.p, kf.gaitCyclePercent, stability.keyFrames[static_cast<std::size_t>(d)]});
    }
    stability.keyFrames = std::move(kept);
  }
  out.stability = std::move(stability);
  return out;
}

TrainingResult trainFromFiles(const std::vector<std::string>& files, const TrainingOptions& options,
                              const Progress& progress) {
  if (files.empty()) throw JobError("no trial given; expected at least one recording file");
  TrialStrides collected = collectStrides(files, options, progress);
  if (collected.strides.empty()) {
    std::string why = "no usable stride in " + std::to_string(files.size()) + " file(s)";
    if (!collected.skipped.empty()) why += " (first: " + collected.skipped.front().file + ": " + collected.skipped.front().reason + ")";
    throw JobError(why);
  }
  if (progress) progress("train", 0, 1, std::to_string(collected.strides.size()) + " strides");
  analysis::ActionModelTrainer::Options to;
  to.varianceThreshold = options.varianceThreshold;
  to.variant = variantTag(collected.variant);
  to.dimensionNames = postureNames(collected.variant);
  analysis::ActionModelTrainer trainer(to);
  trainer.compute(collected.strides);
  if (trainer.info() != analysis::ActionModelTrainer::Status::Ok) {
    std::string why = "training failed: " + trainer.message();
    if (!collected.skipped.empty()) why += "; " + std::to_string(collected.skipped.size()) + " file(s) skipped (first: " +
                                           collected.skipped.front().file + ": " + collected.skipped.front().reason + ")";
    throw JobError(why);
  }
  if (progress) progress("train", 1, 1, "");

  TrainingResult result;
  result.model = trainer.model();
  if (options.bootstrap > 0) {
    if (progress) progress("bootstrap", 0, 1, std::to_string(options.bootstrap) + " resamples");
    analysis::ActionModel::Stability stability =
        modelStability(result.model, collected.strides, to, options.bootstrap, options.bootstrapSeed);
    result.model = applyKeyFramePresenceRule(result.model, std::move(stability), collected.strides, to, options.keyFramePresence);
    if (progress) progress("bootstrap", 1, 1, "");
  }
  result.trials = std::move(collected.trials);
  result.skipped = collected.skipped;
  // Provenance keeps whole files left out too: index -1 = the whole file (no stride of it used).
  for (const auto& s : collected.skipped) result.model.skipped.push_back({-1, s.file, s.reason});
  for (const auto& s : trainer.model().skipped) result.skipped.push_back({s.source, s.reason});
  result.postures = result.model.postureCount;
  for (const auto& t : result.trials)
    if (t.usable && std::find(result.model.markerSets.begin(), result.model.markerSets.end(), t.markerSet) ==
                        result.model.markerSets.end())
      result.model.markerSets.push_back(t.markerSet);
  if (options.lowerBodyTwin && collected.variant == PostureVariant::FullBody) {
    // The lower-body twin: the same strides, the lower-body columns (lower ⊂ full, by entry name).
    const std::vector<std::string> full = postureNames(PostureVariant::FullBody);
    const std::vector<std::string> lowerNames = postureNames(PostureVariant::LowerBody);
    std::vector<analysis::Stride> strides;
    for (const analysis::Stride& f : collected.strides) {
      analysis::Stride s = f;
      s.postures.resize(f.postures.rows(), static_cast<Eigen::Index>(lowerNames.size()));
      for (std::size_t c = 0; c < lowerNames.size(); ++c)
        s.postures.col(static_cast<Eigen::Index>(c)) =
            f.postures.col(std::find(full.begin(), full.end(), lowerNames[c]) - full.begin());
      strides.push_back(std::move(s));
    }
    to.variant = variantTag(PostureVariant::LowerBody);
    to.dimensionNames = lowerNames;
    analysis::ActionModelTrainer twin(to);
    twin.compute(strides);
    if (twin.info() == analysis::ActionModelTrainer::Status::Ok) {
      analysis::ActionModel lowerModel = twin.model();
      lowerModel.markerSets = result.model.markerSets;
      for (const auto& s : collected.skipped) lowerModel.skipped.push_back({-1, s.file, s.reason});
      result.model.variants.push_back(std::move(lowerModel));
    } else {
      result.skipped.push_back({"(lower-body twin)", "not trained: " + twin.message()});
    }
  }
  return result;
}

}  // namespace aspace::cli
