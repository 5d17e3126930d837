// Training time against the number of postures (strides repeated to reach 1e3 .. 1e6 postures:
// the PCA accumulates an n x n covariance in blocks, so time must grow linearly), the PCA step
// alone, and the cost of synchronising one stride to a trained model.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/StrideManifold.h"
#include "aspace/analysis/Synchroniser.h"

using namespace aspace::analysis;

namespace {
// 16-dimensional synthetic gait (three harmonics) at 30 Hz, stride ~1.1 s (34 frames).
std::vector<Stride> makeStrides(long long postures, int n = 16) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd coeff(n, 6);
  for (int d = 0; d < n; ++d)
    for (int h = 0; h < 6; ++h) coeff(d, h) = 0.3 * g(rng) / (1 + h / 2);
  std::vector<Stride> strides;
  long long total = 0;
  for (int i = 0; total < postures; ++i) {
    const int F = 31 + (i % 7);
    Stride s;
    s.postures.resize(F, n);
    s.source = "bench";
    const double eps = 0.3 * std::sin(1.7 * i);
    for (int f = 0; f < F; ++f) {
      const double p = double(f) / (F - 1), tau = p + eps * std::sin(2 * M_PI * p) / (2 * M_PI);
      Eigen::VectorXd basis(6);
      for (int h = 0; h < 3; ++h) {
        basis(2 * h) = std::cos(2 * M_PI * (h + 1) * tau);
        basis(2 * h + 1) = std::sin(2 * M_PI * (h + 1) * tau);
      }
      s.postures.row(f) = (coeff * basis).transpose();
      for (int d = 0; d < n; ++d) s.postures(f, d) += 1e-3 * g(rng);
    }
    total += F;
    strides.push_back(std::move(s));
  }
  return strides;
}
}  // namespace

static void BM_TrainModel(benchmark::State& state) {
  const auto strides = makeStrides(state.range(0));
  long long postures = 0;
  for (const auto& s : strides) postures += s.frameCount();
  for (auto _ : state) {
    ActionModelTrainer trainer;
    trainer.compute(strides);
    if (trainer.info() != ActionModelTrainer::Status::Ok) state.SkipWithError(trainer.message().c_str());
    benchmark::DoNotOptimize(trainer.model().m);
  }
  state.counters["postures"] = double(postures);
  state.counters["strides"] = double(strides.size());
  state.SetComplexityN(postures);
  state.SetItemsProcessed(state.iterations() * postures);
}
BENCHMARK(BM_TrainModel)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

static void BM_PcaOnly(benchmark::State& state) {
  const auto strides = makeStrides(state.range(0));
  std::vector<const Eigen::MatrixXd*> blocks;
  std::vector<const ASpace::ValidFlags*> flags;
  long long postures = 0;
  for (const auto& s : strides) {
    blocks.push_back(&s.postures);
    flags.push_back(&s.valid);
    postures += s.frameCount();
  }
  for (auto _ : state) {
    ASpace a;
    a.compute(blocks, flags);
    benchmark::DoNotOptimize(a.m());
  }
  state.SetComplexityN(postures);
  state.SetItemsProcessed(state.iterations() * postures);
}
BENCHMARK(BM_PcaOnly)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

static void BM_SynchroniseStride(benchmark::State& state) {
  const auto strides = makeStrides(2000);
  ActionModelTrainer trainer;
  trainer.compute(strides);
  const ActionModel& model = trainer.model();
  const ASpace a = model.aspace();
  StrideManifold g;
  g.compute(a.projectRows(strides[3].postures));
  Synchroniser sync(model.synchronisationReference());
  for (auto _ : state) {
    sync.compute(g.spline());
    benchmark::DoNotOptimize(sync.keyFramePhases().data());
  }
  state.counters["keyframes"] = model.keyFrameCount();
  state.counters["frames"] = strides[3].frameCount();
}
BENCHMARK(BM_SynchroniseStride)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
