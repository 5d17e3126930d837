// Time to read the real text recordings (parse + forward kinematics), file already in memory
// (parse) and from disk (read).
#include <benchmark/benchmark.h>

#include "aspace/acquisition/AmcReader.h"
#include "aspace/acquisition/AsfSkeleton.h"
#include "aspace/acquisition/BvhReader.h"
#include "aspace/acquisition/TextParsing.h"
#include "aspace/acquisition/TrcReader.h"

using namespace aspace::acquisition;

namespace {
const std::string kData = ASPACE_DATA_DIR;

void BM_TrcParseSubject01Walk1(benchmark::State& state) {
  const std::string text = readTextFile(kData + "/trc/opensim/subject01_walk1.trc");
  for (auto _ : state) benchmark::DoNotOptimize(TrcReader::parse(text, "subject01_walk1.trc"));
  state.SetBytesProcessed(state.iterations() * text.size());
}
BENCHMARK(BM_TrcParseSubject01Walk1)->Unit(benchmark::kMillisecond);

void BM_AmcParse07_06WithFk(benchmark::State& state) {
  const AsfSkeleton skeleton = AsfSkeleton::read(kData + "/amc/cmu/07.asf");
  const std::string text = readTextFile(kData + "/amc/cmu/07_06.amc");
  for (auto _ : state) benchmark::DoNotOptimize(AmcReader::parse(text, "07_06.amc", skeleton));
  state.SetBytesProcessed(state.iterations() * text.size());
}
BENCHMARK(BM_AmcParse07_06WithFk)->Unit(benchmark::kMillisecond);

void BM_BvhParse131_01WithFk(benchmark::State& state) {
  const std::string text = readTextFile(kData + "/bvh/cmu/131_01.bvh");
  for (auto _ : state) benchmark::DoNotOptimize(BvhReader::parse(text, "131_01.bvh"));
  state.SetBytesProcessed(state.iterations() * text.size());
}
BENCHMARK(BM_BvhParse131_01WithFk)->Unit(benchmark::kMillisecond);

void BM_AmcRead07_06FromDisk(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(AmcReader::read(kData + "/amc/cmu/07_06.amc"));
}
BENCHMARK(BM_AmcRead07_06FromDisk)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
