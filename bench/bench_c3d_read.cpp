// C3D read throughput over every readable C3D file bundled in data/, against a deliberately naive
// reader that pulls each 2-4 byte value through std::ifstream::read (the per-value approach of
// ezc3d, whose issue #369 reports ~7 MB/s). Both produce the same MarkerSequence layout.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "aspace/acquisition/C3dNumberDecoder.h"
#include "aspace/acquisition/C3dReader.h"
#include "aspace/acquisition/ReadError.h"

using namespace aspace::acquisition;
namespace analysis = aspace::analysis;

namespace {

struct Corpus {
  std::vector<std::string> paths;
  std::vector<std::vector<std::uint8_t>> contents;
  std::int64_t bytes = 0;
};

const Corpus& corpus() {
  static const Corpus c = [] {
    Corpus out;
    std::vector<std::string> all;
    for (const auto& e : std::filesystem::recursive_directory_iterator(ASPACE_DATA_DIR)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (e.is_regular_file() && ext == ".c3d") all.push_back(e.path().string());
    }
    std::sort(all.begin(), all.end());
    for (const auto& p : all) {
      try {
        C3dReader::read(p);
      } catch (const ReadError&) {
        continue;  // Empty.c3d: nothing to measure
      }
      std::ifstream in(p, std::ios::binary);
      std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
      out.bytes += static_cast<std::int64_t>(bytes.size());
      out.paths.push_back(p);
      out.contents.push_back(std::move(bytes));
    }
    return out;
  }();
  return c;
}

// The naive baseline: header fields, then every point and analog value one ifstream::read at a time.
analysis::MarkerSequence naiveRead(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint8_t b[4];
  auto raw = [&](std::streamoff at, int n) {
    in.seekg(at);
    in.read(reinterpret_cast<char*>(b), n);
  };
  raw(0, 2);
  const int param_block = b[0];
  raw((param_block - 1) * 512 + 3, 1);
  const C3dNumberDecoder dec(static_cast<C3dProcessor>(b[0]));
  auto word = [&](int n) {
    raw(2 * (n - 1), 2);
    return dec.uint16(b);
  };
  const int points = word(2), analog = word(3), first = word(4), last = word(5), data_start = word(9);
  raw(12, 4);
  const float scale = dec.float32(b);
  raw(20, 4);
  const float rate = dec.float32(b);
  const bool is_float = scale < 0;
  const int frames = last - first + 1;
  analysis::MarkerSequence seq;
  seq.rate_hz = rate;
  seq.labels.resize(static_cast<std::size_t>(points));
  seq.positions.resize(frames, 3 * points);
  seq.missing.resize(frames, points);
  seq.residual.resize(frames, points);
  in.seekg(static_cast<std::streamoff>(data_start - 1) * 512);
  const double s = std::abs(scale) * 0.001;
  auto value = [&]() -> double {
    if (is_float) {
      in.read(reinterpret_cast<char*>(b), 4);
      return dec.float32(b);
    }
    in.read(reinterpret_cast<char*>(b), 2);
    return dec.int16(b);
  };
  int f = 0;
  for (; f < frames && in; ++f) {
    for (int m = 0; m < points; ++m) {
      const double x = value(), y = value(), z = value(), w = value();
      const bool missing = w < 0;
      const double k = is_float ? 0.001 : s;
      seq.positions(f, 3 * m) = missing ? std::numeric_limits<double>::quiet_NaN() : x * k;
      seq.positions(f, 3 * m + 1) = missing ? std::numeric_limits<double>::quiet_NaN() : y * k;
      seq.positions(f, 3 * m + 2) = missing ? std::numeric_limits<double>::quiet_NaN() : z * k;
      seq.missing(f, m) = missing;
      seq.residual(f, m) = missing ? -1.0f : static_cast<float>((static_cast<int>(w) & 0xFF) * s);
    }
    for (int a = 0; a < analog; ++a) benchmark::DoNotOptimize(value());
  }
  return seq;
}

void BM_C3dReader_FromFile(benchmark::State& state) {
  const Corpus& c = corpus();
  for (auto _ : state)
    for (const auto& p : c.paths) benchmark::DoNotOptimize(C3dReader::read(p).markers.positions.data());
  state.SetBytesProcessed(state.iterations() * c.bytes);
  state.counters["files"] = static_cast<double>(c.paths.size());
}

void BM_C3dReader_FromMemory(benchmark::State& state) {
  const Corpus& c = corpus();
  for (auto _ : state)
    for (std::size_t i = 0; i < c.paths.size(); ++i)
      benchmark::DoNotOptimize(C3dReader::read(c.contents[i], c.paths[i]).markers.positions.data());
  state.SetBytesProcessed(state.iterations() * c.bytes);
}

void BM_NaivePerValueIfstream(benchmark::State& state) {
  const Corpus& c = corpus();
  for (auto _ : state)
    for (const auto& p : c.paths) benchmark::DoNotOptimize(naiveRead(p).positions.data());
  state.SetBytesProcessed(state.iterations() * c.bytes);
}

// Largest single file (AlbertoREAL, 2.5 MB): the point-decoding loop dominates.
void BM_C3dReader_LargestFileFromMemory(benchmark::State& state) {
  const Corpus& c = corpus();
  std::size_t largest = 0;
  for (std::size_t i = 1; i < c.contents.size(); ++i)
    if (c.contents[i].size() > c.contents[largest].size()) largest = i;
  for (auto _ : state)
    benchmark::DoNotOptimize(C3dReader::read(c.contents[largest], c.paths[largest]).markers.positions.data());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(c.contents[largest].size()));
  state.SetLabel(std::filesystem::path(c.paths[largest]).filename().string());
}

}  // namespace

BENCHMARK(BM_C3dReader_FromFile)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReader_FromMemory)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NaivePerValueIfstream)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_C3dReader_LargestFileFromMemory)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
