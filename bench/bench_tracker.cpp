// The phase tracker alone, per frame, on real aSpace coordinates (CMU 35_01 projected into a
// model of CMU 07): BM_PhaseTrackerUpdate is a full update (predict, posture likelihood, summary),
// BM_PhaseTrackerPredictOnly a frame without posture (prediction and summary: the belief's fixed
// cost), BM_PhaseTrackerHeelObservation an update that also fuses one heel-peak observation (two
// frames per stride do this).
#include <benchmark/benchmark.h>

#include <vector>

#include "../cli/TrainingJob.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/PhaseTracker.h"
#include "aspace/analysis/OnlineModel.h"
#include "aspace/analysis/SessionTracker.h"

using namespace aspace;

namespace {
struct Fixture {
  std::shared_ptr<const analysis::OnlineModel> model;
  std::vector<Eigen::VectorXd> coords;  // aSpace coordinates of every valid frame of 35_01
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture out;
    std::vector<std::string> files;
    for (int i = 1; i <= 11; ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "%s/amc/cmu/07_%02d.amc", ASPACE_DATA_DIR, i);
      files.push_back(name);
    }
    cli::TrainingOptions options;
    options.variant = "full";
    out.model = analysis::OnlineModel::fromActionModel(cli::trainFromFiles(files, options).model);
    const acquisition::Recording rec = acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/amc/cmu/35_01.amc");
    const acquisition::FileFrameSource source(rec, 30.0);
    analysis::SessionTracker tracker(out.model, source.resampled().labels, rec.declared_up_axis, 30.0);
    proto::MarkerFrame frame;
    std::vector<double> xyz(static_cast<std::size_t>(tracker.markerCount()) * 3);
    for (int k = 0; k < source.framesPerPass(); ++k) {
      source.fill(k, 0, frame);
      for (int i = 0; i < static_cast<int>(xyz.size()); ++i) xyz[i] = frame.xyz(i);
      tracker.process(xyz.data(), frame.time_s());
      if (tracker.postureValid()) out.coords.push_back(tracker.aspace());
    }
    return out;
  }();
  return f;
}

void run(benchmark::State& state, bool posture, bool observe) {
  const Fixture& f = fixture();
  analysis::PhaseTracker tracker(f.model->reference, f.model->tracker);
  const analysis::PhaseObservation heel{0.95, 0, 0.015};
  std::size_t k = 0;
  double t = 0;
  for (auto _ : state) {
    t += 1 / 30.0;
    analysis::PhaseObservation o = heel;
    o.time_s = t - 1 / 60.0;
    const auto& e = tracker.update(posture ? f.coords[k].data() : nullptr, t,
                                   std::span<const analysis::PhaseObservation>(&o, observe ? 1 : 0));
    benchmark::DoNotOptimize(e.phase);
    if (++k == f.coords.size()) k = 0;
  }
  state.counters["phase_bins"] = f.model->reference.phaseBins();
  state.counters["frequency_rows"] = f.model->tracker.frequency_bins;
  state.counters["m"] = f.model->reference.dimensions();
}
}  // namespace

void BM_PhaseTrackerUpdate(benchmark::State& state) { run(state, true, false); }
void BM_PhaseTrackerPredictOnly(benchmark::State& state) { run(state, false, false); }
void BM_PhaseTrackerHeelObservation(benchmark::State& state) { run(state, true, true); }
BENCHMARK(BM_PhaseTrackerUpdate)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PhaseTrackerPredictOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PhaseTrackerHeelObservation)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
