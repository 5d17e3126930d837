#include "WalkerTraining.h"

#include <ostream>
#include <stdexcept>

#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/RecordingReader.h"
#include "TrainingJob.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace aspace::cli {

using namespace aspace::analysis;

ActionModel trainOnRecordings(const std::vector<std::string>& files, std::ostream* log) {
  // The shared training job (`aspace train`), full-body: the online model's posture.
  TrainingOptions options;
  options.variant = "full";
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

std::vector<double> rightFootStrikes(const acquisition::Recording& recording, std::string& source) {
  std::vector<double> strikes = acquisition::footStrikeTimes(recording, true);
  if (strikes.size() >= 2) {
    source = "events";
    return strikes;
  }
  source = "detected";
  strikes.clear();
  TrialAnalyser::Options options;
  options.declared_up_axis = recording.declared_up_axis;
  const TrialAnalysis a = TrialAnalyser(options).analyse(recording.markers, recording.timeOfRow(0), {});
  for (const FootStrike& s : a.detected_strikes)
    if (s.right) strikes.push_back(s.time_s);
  return strikes;
}

}  // namespace aspace::cli
