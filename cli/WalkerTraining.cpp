#include "WalkerTraining.h"

#include <ostream>
#include <stdexcept>

#include "aspace/acquisition/GaitEvents.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/TrialAnalyser.h"

namespace aspace::cli {

using namespace aspace::analysis;

ActionModel trainOnRecordings(const std::vector<std::string>& files, std::ostream* log) {
  std::vector<Stride> strides;
  for (const std::string& file : files) {
    const acquisition::Recording r = acquisition::readRecording(file);
    const TrialAnalysis a = TrialAnalyser().analyse(r.markers, r.timeOfRow(0), acquisition::footStrikeTimes(r, true));
    if (!a.marker_set.set) throw std::runtime_error(file + ": no marker-set preset matches its labels");
    if (a.variant != PostureVariant::FullBody)
      throw std::runtime_error(file + ": its markers do not give the full-body posture the online model uses");
    int used = 0;
    for (const StrideSpan& span : a.strides) {
      Stride s;
      const int F = span.last_frame - span.first_frame + 1;
      s.postures = a.postures.values.middleRows(span.first_frame, F);
      s.valid.resize(F);
      for (int f = 0; f < F; ++f) s.valid(f) = a.postures.valid[span.first_frame + f] != 0;
      s.source = file;
      strides.push_back(std::move(s));
      ++used;
    }
    if (log) *log << "train: " << file << ": " << used << " strides (" << (a.strides.empty() ? "none" : a.strides.front().source) << ")\n";
  }
  if (strides.empty()) throw std::runtime_error("training: no strides in the " + std::to_string(files.size()) + " files");
  ActionModelTrainer::Options o;
  o.variant = "full-body-" + std::to_string(BodyModel::postureSize(PostureVariant::FullBody));
  for (int i = 0; i < BodyModel::postureSize(PostureVariant::FullBody); ++i)
    o.dimensionNames.push_back(BodyModel::entryName(PostureVariant::FullBody, i));
  ActionModelTrainer trainer(o);
  if (trainer.compute(strides).info() != ActionModelTrainer::Status::Ok)
    throw std::runtime_error("training failed: " + trainer.message());
  if (log) *log << "train: " << trainer.model().stridesUsed << " strides used, m = " << trainer.model().m << ", "
                << trainer.model().keyFrameCount() << " key-frames\n";
  return trainer.model();
}

std::vector<double> rightFootStrikes(const acquisition::Recording& recording, std::string& source) {
  std::vector<double> strikes = acquisition::footStrikeTimes(recording, true);
  if (strikes.size() >= 2) {
    source = "events";
    return strikes;
  }
  source = "detected";
  strikes.clear();
  const TrialAnalysis a = TrialAnalyser().analyse(recording.markers, recording.timeOfRow(0), {});
  for (const FootStrike& s : a.detected_strikes)
    if (s.right) strikes.push_back(s.time_s);
  return strikes;
}

}  // namespace aspace::cli
