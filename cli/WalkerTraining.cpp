#include "WalkerTraining.h"

#include <ostream>

#include "TrainingJob.h"
#include "aspace/analysis/ActionModelTrainer.h"

namespace aspace::cli {

using namespace aspace::analysis;

ActionModel trainOnRecordings(const std::vector<std::string>& files, std::ostream* log, const std::string& variant) {
  // The shared training job (`aspace train`); full body unless asked (the accuracy suite trains
  // lower-body models, which every walker in data/ can give).
  TrainingOptions options;
  options.variant = variant;
  TrainingResult result = trainFromFiles(files, options);
  if (log) {
    for (const TrialReport& t : result.trials)
      *log << "train: " << t.file << ": " << (t.usable ? std::to_string(t.strides) + " strides (" + t.strideSource + ")" : t.error)
           << "\n";
    *log << "train: " << result.model.stridesUsed << " strides used, m = " << result.model.m << ", "
         << result.model.keyFrameCount() << " key-frames\n";
  }
  return std::move(result.model);
}

}  // namespace aspace::cli
