#pragma once
// cli — the offline training path shared by `aspace train` and `aspace demo`: read each trial,
// analyse it (marker set, up axis, 30 Hz postures, strides from events or detected), pool the
// strides of one posture variant and train the action model (analysis::ActionModelTrainer).
// Every file or stride that is not used is reported with the reason; nothing is dropped silently.
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "ClinicalComparison.h"
#include "aspace/analysis/ActionModel.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/BodyModel.h"
#include "aspace/analysis/Stride.h"

namespace aspace::cli {

/// A training or comparison input that cannot be used at all (what was expected, what was found).
class JobError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrialOptions {
  std::string markerSet;  ///< preset name (MarkerSetCatalog) or marker-set JSON file; empty = choose per file
  double rateHz = 0.0;    ///< recordings' rate when their files state none (AMC); 0 = the files'
  std::string subject;    ///< several subjects in a file: this one only; empty = each as a trial
  std::string variant;    ///< "full", "lower", or empty = full when every trial fills it, else lower
  bool clinical = false;  ///< also each stride's clinical angles, events and joints (TrialStrides::clinical)
  /// Walker of a file, given explicitly (`compare --walker FILE=NAME`): file as given -> walker. Wins
  /// over the recording's subject and the CMU file-name rule (walkerOfTrial).
  std::map<std::string, std::string> walkers;
};

struct TrainingOptions : TrialOptions {
  double varianceThreshold = 0.95;
  /// A full-body model also trains its lower-body twin on the same strides and carries it
  /// (ActionModel::variants), so recordings without arm or head markers can be tracked with it.
  bool lowerBodyTwin = true;
  /// Resamples of the training trials (with replacement) for the model's stability; 0 = none.
  int bootstrap = 0;
  std::uint64_t bootstrapSeed = 18;
  /// With bootstrap > 0: key-frames present in fewer than this share of the resamples are left out
  /// of the model (analysis::KeyFramePresenceRule; recorded in ActionModel::Stability::dropped);
  /// 0 keeps every key-frame. Without bootstrap nothing is measured and nothing is dropped.
  double keyFramePresence = 0.8;
};

/// What one input file gave.
struct TrialReport {
  std::string file;
  std::string subject;     ///< the subject when the file holds several (or --subject): one report each
  bool usable = false;
  std::string error;       ///< why the whole file is unusable (empty when usable)
  std::string markerSet;   ///< marker set used (preset or user set name)
  int jointsResolved = 0;  ///< body-model joints it resolves
  std::vector<std::string> warnings;  ///< what the reader and the analysis assumed
  std::string variant;     ///< "full" / "lower": the richest the file fills
  std::string strideSource;  ///< "events" (file's foot strikes) or "detected"
  double rateHz = 0.0;     ///< file's rate
  int frames = 0;          ///< postures at 30 Hz
  int strides = 0;         ///< strides cut from it (before the trainer's own screening)
  std::string walker;      ///< who walked it (walkerOfTrial); empty = not known
  std::string walkerSource;  ///< "option", "subject" or "cmu file name"; empty when not known
};

/// A file or stride left out, and why.
struct SkippedInput {
  std::string file;
  std::string reason;
};

struct TrialStrides {
  analysis::PostureVariant variant = analysis::PostureVariant::FullBody;
  std::vector<analysis::Stride> strides;  ///< source = file path
  std::vector<TrialReport> trials;        ///< one per input file, input order
  std::vector<SkippedInput> skipped;      ///< whole files left out
  std::vector<ClinicalStride> clinical;   ///< with TrialOptions::clinical: one per stride, same order
  std::vector<std::string> walkers;       ///< one per stride: its trial's walker ("" = not known)
  std::vector<std::string> walkerSources; ///< one per stride: TrialReport::walkerSource
};

/// Who walked a trial, in this order: the explicit `walkers` entry for the file; the recording's
/// subject (C3D SUBJECTS:NAMES or SUBJECT:NAME, or the subject prefix of a multi-subject file); for a
/// file named as the CMU database names its trials, `NN_MM.ext` (subject NN, trial MM), "cmu-NN"
/// (as data/splits.json names them). Empty when none applies. `source` says which rule gave it.
std::string walkerOfTrial(const std::string& file, const std::string& subject,
                          const std::map<std::string, std::string>& walkers, std::string& source);

/// stage ("read", "train"), item done so far, total, current item.
using Progress = std::function<void(const std::string& stage, int done, int total, const std::string& item)>;

/// Reads and analyses files, returns the strides of one variant. `forced` (if set) imposes the
/// variant (a model's); otherwise options.variant decides. Throws JobError if a forced or
/// requested variant is unknown; files that cannot give strides are reported in `skipped`.
TrialStrides collectStrides(const std::vector<std::string>& files, const TrialOptions& options,
                            const Progress& progress = {},
                            const analysis::PostureVariant* forced = nullptr);

/// Posture entry names of a variant ("u", "hip.elevation", ...).
std::vector<std::string> postureNames(analysis::PostureVariant variant);
/// Variant tag stored in a model (BodyModel::variantTag, as a string).
std::string variantTag(analysis::PostureVariant variant);

struct TrainingResult {
  analysis::ActionModel model;
  std::vector<TrialReport> trials;
  /// Whole files and single strides left out (the model's provenance holds the same list).
  std::vector<SkippedInput> skipped;
  long long postures = 0;  ///< valid postures pooled
};

/// The model's stability (analysis::ActionModel::Stability): `resamples` times, the usable trials are
/// drawn with replacement (all strides of a drawn trial come along) and the model retrained with the
/// same options; each resample's key-frames are matched one-to-one to the model's (nearest by % of
/// cycle, within half the gap to the model key-frame's neighbours). A resample whose training fails
/// counts as one with no key-frame.
analysis::ActionModel::Stability modelStability(const analysis::ActionModel& model, const std::vector<analysis::Stride>& strides,
                                                const analysis::ActionModelTrainer::Options& options, int resamples,
                                                std::uint64_t seed);

/// Applies the key-frame presence rule to a model trained on `strides` with `options` whose stability
/// was measured (modelStability): when key-frames fall below `minPresence`, retrains without them
/// (the kept ones renumbered 0, 1, ... in phase order) and records the dropped ones and the rule in
/// the returned model's stability. Throws JobError if the share is outside [0, 1] or retraining fails.
analysis::ActionModel applyKeyFramePresenceRule(const analysis::ActionModel& model, analysis::ActionModel::Stability stability,
                                                const std::vector<analysis::Stride>& strides,
                                                const analysis::ActionModelTrainer::Options& options, double minPresence);

/// Reads, analyses and trains. Throws JobError: no usable stride, fewer than 2 strides, a variant
/// the trials cannot fill, a training step that fails (message from the trainer).
TrainingResult trainFromFiles(const std::vector<std::string>& files, const TrainingOptions& options,
                              const Progress& progress = {});

}  // namespace aspace::cli
