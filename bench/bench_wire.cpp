// Per-frame cost of the wire path on a real recording (subject01_walk1.trc, 41 markers, 30 Hz):
// filling a MarkerFrame from the FileFrameSource, serializing it, decoding it with WireCodec, and
// the sequence bookkeeping a receiver does. No sockets: these are the CPU costs a 30 Hz session adds.
#include <benchmark/benchmark.h>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/WireCodec.h"

using namespace aspace::stream;

namespace {
const aspace::acquisition::FileFrameSource& walk() {
  static const aspace::acquisition::FileFrameSource source(
      aspace::acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc"));
  return source;
}

aspace::proto::MarkerFrame frameAt(int k) {
  aspace::proto::MarkerFrame frame;
  walk().fill(k, 0, frame);
  frame.set_session("subject01_walk1");
  frame.set_sequence(k);
  WireCodec::stamp(frame);
  return frame;
}
}  // namespace

static void BM_FillMarkerFrame(benchmark::State& state) {
  aspace::proto::MarkerFrame frame;
  int k = 0;
  for (auto _ : state) {
    walk().fill(k, 0, frame);
    benchmark::DoNotOptimize(frame.xyz_size());
    if (++k == walk().framesPerPass()) k = 0;
  }
}
BENCHMARK(BM_FillMarkerFrame);

static void BM_SerializeMarkerFrame(benchmark::State& state) {
  const auto frame = frameAt(10);
  std::string bytes;
  for (auto _ : state) {
    frame.SerializeToString(&bytes);
    benchmark::DoNotOptimize(bytes.data());
  }
  state.counters["bytes"] = double(bytes.size());
}
BENCHMARK(BM_SerializeMarkerFrame);

static void BM_DecodeMarkerFrame(benchmark::State& state) {
  const std::string bytes = frameAt(10).SerializeAsString();
  WireCodec codec;
  Envelope envelope;
  for (auto _ : state) {
    if (codec.decode("frames/subject01_walk1", bytes, envelope) != DecodeStatus::Ok) state.SkipWithError("decode");
    benchmark::DoNotOptimize(envelope.message.index());
  }
}
BENCHMARK(BM_DecodeMarkerFrame);

static void BM_RejectGarbage(benchmark::State& state) {
  std::string bytes = frameAt(10).SerializeAsString();
  bytes.resize(bytes.size() / 2);  // truncated mid-field
  WireCodec codec;
  Envelope envelope;
  for (auto _ : state) benchmark::DoNotOptimize(codec.decode("frames/subject01_walk1", bytes, envelope));
}
BENCHMARK(BM_RejectGarbage);

static void BM_SequenceAndCache(benchmark::State& state) {
  // The per-frame bookkeeping of a receiver (gap check) and a publisher (last-value cache).
  const std::string bytes = frameAt(10).SerializeAsString();
  SequenceTracker sequences;
  StateCache cache;
  std::uint64_t seq = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sequences.observe("frames/subject01_walk1", 1, seq++));
    cache.update("frames/subject01_walk1", bytes);
  }
}
BENCHMARK(BM_SequenceAndCache);

BENCHMARK_MAIN();
