// `aspace train TRIAL... --out MODEL [--variance 0.95] [--marker-set PRESET|FILE] [--variant full|lower]
// [--rate HZ] [--subject NAME] [--bootstrap N [--keyframe-presence S]] [--json]`: pools the strides of all trials (each subject
// of a multi-subject file is a trial), trains the action model (aSpace, key-frames, p-action; a
// full-body model carries its lower-body twin) and saves it as a model file; prints its summary.
#include <iostream>

#include "Command.h"
#include "ModelSummary.h"
#include "Progress.h"
#include "TrainingJob.h"
#include "aspace/model/ModelFile.h"

namespace aspace::cli {
namespace {

struct TrainArgs {
  std::vector<std::string> files;
  std::string out;
  TrainingOptions options;
  bool json = false;
};

int runTrain(const TrainArgs& args) {
  TrainingResult result;
  try {
    result = trainFromFiles(args.files, args.options, terminalProgress("train"));
  } catch (const JobError& e) {
    endProgress();
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  endProgress();
  model::ModelFile::save(result.model, args.out);
  if (args.json) {
    nlohmann::json j = modelSummaryJson(result.model);
    j["model"] = args.out;
    nlohmann::json trials = nlohmann::json::array();
    for (const auto& t : result.trials)
      trials.push_back({{"file", t.file}, {"usable", t.usable}, {"error", t.error}, {"marker_set", t.markerSet},
                        {"variant", t.variant}, {"stride_source", t.strideSource}, {"rate_hz", t.rateHz},
                        {"frames", t.frames}, {"strides", t.strides}, {"subject", t.subject},
                        {"joints_resolved", t.jointsResolved}, {"warnings", t.warnings}});
    j["trials"] = trials;
    std::cout << j.dump(2) << "\n";
  } else {
    printModelSummary(result.model, std::cout);
    std::cout << "model written to " << args.out << "\n";
  }
  return 0;
}

}  // namespace

ASPACE_REGISTER_COMMAND(train, "train", "Train an action model (aSpace, key-frames, p-action) from walking trials",
                        [](CLI::App& sub) -> std::function<int()> {
                          auto args = std::make_shared<TrainArgs>();
                          sub.add_option("TRIAL", args->files, "recordings (C3D, TRC, AMC, BVH)")->required();
                          sub.add_option("--out,-o", args->out, "model file to write")->required();
                          sub.add_option("--variance", args->options.varianceThreshold,
                                         "explained variance that fixes m")
                              ->check(CLI::Range(0.01, 1.0));
                          sub.add_option("--marker-set", args->options.markerSet,
                                         "marker-set preset or JSON file (default: best preset per file)");
                          sub.add_option("--rate", args->options.rateHz,
                                         "frame rate of recordings whose files state none (AMC; default 120 with a warning)")
                              ->check(CLI::PositiveNumber);
                          sub.add_option("--subject", args->options.subject,
                                         "several subjects in a file: train on this one (default: each subject)");
                          sub.add_flag("!--no-lower-twin", args->options.lowerBodyTwin,
                                       "a full-body model does not carry its lower-body twin");
                          sub.add_option("--variant", args->options.variant, "full or lower (default: full if every trial fills it)")
                              ->check(CLI::IsMember({"full", "lower"}));
                          auto* bootstrap = sub.add_option("--bootstrap", args->options.bootstrap,
                                         "resample the training trials N times: m and each key-frame's presence and interval")
                              ->check(CLI::Range(0, 10000));
                          sub.add_option("--keyframe-presence", args->options.keyFramePresence,
                                         "with --bootstrap: drop key-frames present in fewer than this share of the "
                                         "resamples (default 0.8; 0 keeps all)")
                              ->check(CLI::Range(0.0, 1.0))
                              ->needs(bootstrap);
                          sub.add_flag("--json", args->json, "print the summary as JSON");
                          return [args] { return runTrain(*args); };
                        });

}  // namespace aspace::cli
