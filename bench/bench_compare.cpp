// Compare time: CMU subject 7 against subject 35 in the model trained on both (data/amc/cmu),
// from strides in memory (synchronisation, own p-actions, three alignments, statistics) with
// each performer's strides repeated x1, x4, x16; and end to end from the files with the report
// written (reading 25 AMC files, writing summary.json, curves.csv, report.html).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "ComparisonJob.h"
#include "TrainingJob.h"
#include "aspace/report/ReportWriter.h"

using namespace aspace;

namespace {
std::vector<std::string> subject(int s) {
  std::vector<std::string> files;
  const std::vector<int> trials = s == 7 ? std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}
                                         : std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 15, 16};
  for (int i : trials)
    files.push_back(std::string(ASPACE_DATA_DIR) + "/amc/cmu/" + (s == 7 ? "07_" : "35_") + (i < 10 ? "0" : "") + std::to_string(i) + ".amc");
  return files;
}
struct Fixture {
  analysis::ActionModel model;
  std::vector<analysis::Stride> a, b;
};
const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    auto files = subject(7);
    const auto more = subject(35);
    files.insert(files.end(), more.begin(), more.end());
    x.model = cli::trainFromFiles(files, {}).model;
    x.a = cli::collectStrides(subject(7), {}).strides;
    x.b = cli::collectStrides(subject(35), {}).strides;
    return x;
  }();
  return f;
}
cli::PerformerStrides times(const std::string& label, const std::vector<analysis::Stride>& s, int k) {
  cli::PerformerStrides p;
  p.label = label;
  for (int i = 0; i < k; ++i) p.strides.insert(p.strides.end(), s.begin(), s.end());
  return p;
}
}  // namespace

static void BM_CompareStrides(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto a = times("07", f.a, static_cast<int>(state.range(0))), b = times("35", f.b, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const report::ComparisonResult r = cli::compareStrides(f.model, a, b);
    benchmark::DoNotOptimize(r.ranking.data());
  }
  state.counters["strides"] = double(a.strides.size() + b.strides.size());
  state.SetComplexityN(static_cast<long long>(a.strides.size() + b.strides.size()));
}
BENCHMARK(BM_CompareStrides)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

static void BM_CompareWalkersWithReport(benchmark::State& state) {
  const Fixture& f = fixture();
  const std::string out = (std::filesystem::temp_directory_path() / "aspace_bench_compare").string();
  for (auto _ : state) {
    const report::ComparisonResult r = cli::compareWalkers(f.model, subject(7), subject(35), {"07", "35"}, out);
    benchmark::DoNotOptimize(r.ranking.data());
  }
}
BENCHMARK(BM_CompareWalkersWithReport)->Unit(benchmark::kMillisecond);

static void BM_WriteReport(benchmark::State& state) {
  const Fixture& f = fixture();
  const report::ComparisonResult r = cli::compareStrides(f.model, times("07", f.a, 1), times("35", f.b, 1));
  for (auto _ : state) {
    const std::string html = report::ReportWriter::html(r);
    benchmark::DoNotOptimize(html.data());
    state.counters["html_bytes"] = double(html.size());
  }
}
BENCHMARK(BM_WriteReport)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
