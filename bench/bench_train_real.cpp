// Training time and heap memory against the number of postures, on REAL strides: the 43 strides of
// CMU subjects 7 and 35 (data/amc/cmu, read once through the training job's reader) repeated to
// reach 1e3 .. 1e6 postures. Counters: postures, strides, peak heap bytes during training above
// the input (malloc interposed, bench/BenchHeap.h) and bytes per posture. Must scale linearly.
#include <benchmark/benchmark.h>

#include "BenchHeap.h"
#include "TrainingJob.h"
#include "aspace/analysis/ActionModelTrainer.h"

using namespace aspace;

namespace {
const std::vector<analysis::Stride>& realStrides() {
  static const std::vector<analysis::Stride> s = [] {
    std::vector<std::string> files;
    for (int i = 1; i <= 11; ++i) files.push_back(std::string(ASPACE_DATA_DIR) + "/amc/cmu/" + (i < 10 ? "07_0" : "07_") + std::to_string(i) + ".amc");
    for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 15, 16})
      files.push_back(std::string(ASPACE_DATA_DIR) + "/amc/cmu/" + (i < 10 ? "35_0" : "35_") + std::to_string(i) + ".amc");
    return cli::collectStrides(files, {}).strides;
  }();
  return s;
}

std::vector<analysis::Stride> repeated(long long postures) {
  std::vector<analysis::Stride> out;
  long long total = 0;
  for (size_t i = 0; total < postures; ++i) {
    out.push_back(realStrides()[i % realStrides().size()]);
    total += out.back().frameCount();
  }
  return out;
}
}  // namespace

static void BM_TrainRealStrides(benchmark::State& state) {
  const auto strides = repeated(state.range(0));
  long long postures = 0;
  for (const auto& s : strides) postures += s.frameCount();
  long long peak = 0;
  for (auto _ : state) {
    const long long base = bench::startHeapPeak();
    {
      analysis::ActionModelTrainer::Options o;
      o.variant = "full-body-37";
      analysis::ActionModelTrainer trainer(o);
      trainer.compute(strides);
      if (trainer.info() != analysis::ActionModelTrainer::Status::Ok) state.SkipWithError(trainer.message().c_str());
      benchmark::DoNotOptimize(trainer.model().m);
    }
    peak = std::max(peak, bench::heapPeakSince(base));
  }
  state.counters["postures"] = double(postures);
  state.counters["strides"] = double(strides.size());
  state.counters["peak_heap_MB"] = peak / 1e6;
  state.counters["heap_B_per_posture"] = double(peak) / postures;
  state.SetComplexityN(postures);
  state.SetItemsProcessed(state.iterations() * postures);
}
BENCHMARK(BM_TrainRealStrides)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN)->Iterations(1);
BENCHMARK_MAIN();
