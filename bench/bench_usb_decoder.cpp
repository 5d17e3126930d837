// USB device framing throughput: the real walk (data/trc/opensim/subject01_walk1.trc, 41 markers,
// 76 frames at 30 Hz) framed as a device sends it, repeated to ~1 MB, fed in 512-byte chunks (a
// high-speed bulk packet). Side by side: memcpy of the same bytes, CRC-32 alone, protobuf parse
// of the payloads alone, the framing decoder, and the whole DeviceFrameSource (decode + parse +
// checks + NaN/missing). MB/s is bytes_per_second, frames/s is items_per_second.
#include <benchmark/benchmark.h>

#include <cstring>
#include <string>
#include <vector>

#include "aspace/acquisition/Crc32.h"
#include "aspace/acquisition/DeviceFrameDecoder.h"
#include "aspace/acquisition/DeviceFrameEncoder.h"
#include "aspace/acquisition/DeviceFrameSource.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"

using namespace aspace::acquisition;

namespace {

struct Walk {
  std::string stream;
  std::vector<std::string> payloads;
  std::int64_t frames = 0;
  Walk() {
    const Recording rec = TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc");
    const FileFrameSource source(rec, 30.0);
    DeviceFrameEncoder::appendDescriptor(source.sessionInfo("bench", false), stream);
    aspace::proto::MarkerFrame f;
    std::uint32_t counter = 0;
    while (stream.size() < (1u << 20)) {
      for (int k = 0; k < source.framesPerPass(); ++k, ++frames) {
        source.fill(k, 0, f);
        payloads.push_back(f.SerializeAsString());
        DeviceFrameEncoder::appendFrame(counter++, f, stream);
      }
    }
  }
  std::span<const std::uint8_t> bytes() const { return {reinterpret_cast<const std::uint8_t*>(stream.data()), stream.size()}; }
};

const Walk& walk() {
  static const Walk w;
  return w;
}

constexpr std::size_t kChunk = 512;

void finish(benchmark::State& state) {
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(walk().stream.size()));
  state.SetItemsProcessed(std::int64_t(state.iterations()) * walk().frames);
  state.counters["frame_bytes"] = double(walk().stream.size()) / double(walk().frames);
}

void BM_Memcpy(benchmark::State& state) {
  const auto b = walk().bytes();
  std::vector<std::uint8_t> dst(2 * DeviceProtocol::kMaxMessage);
  for (auto _ : state) {
    for (std::size_t at = 0; at < b.size(); at += kChunk) {
      const std::size_t n = std::min(kChunk, b.size() - at);
      std::memcpy(dst.data() + (at % DeviceProtocol::kMaxMessage), b.data() + at, n);
    }
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
  finish(state);
}
BENCHMARK(BM_Memcpy);

void BM_Crc32Only(benchmark::State& state) {
  const auto b = walk().bytes();
  for (auto _ : state) benchmark::DoNotOptimize(Crc32::of(b));
  finish(state);
}
BENCHMARK(BM_Crc32Only);

void BM_ProtobufParseOnly(benchmark::State& state) {
  aspace::proto::MarkerFrame f;
  for (auto _ : state) {
    for (const auto& p : walk().payloads) {
      f.ParseFromString(p);
      benchmark::DoNotOptimize(f.xyz_size());
    }
  }
  finish(state);
}
BENCHMARK(BM_ProtobufParseOnly);

void BM_FramingDecoder(benchmark::State& state) {
  const auto b = walk().bytes();
  DeviceFrameDecoder d;
  std::int64_t messages = 0;
  for (auto _ : state) {
    for (std::size_t at = 0; at < b.size(); at += kChunk)
      d.feed(b.subspan(at, std::min(kChunk, b.size() - at)), [&](const DeviceMessage& m) { messages += m.payload.size() > 0; });
  }
  benchmark::DoNotOptimize(messages);
  finish(state);
}
BENCHMARK(BM_FramingDecoder);

struct NullSink : FrameSink {
  void onSourceState(aspace::proto::SourceState, const std::string&) override {}  // DeviceFrameSource never calls it
  std::int64_t frames = 0;
  void onDescriptor(const aspace::proto::SessionInfo&) override {}
  void onFrame(aspace::proto::MarkerFrame& f) override { frames += f.xyz_size(); }
};

void BM_DeviceFrameSource(benchmark::State& state) {
  const auto b = walk().bytes();
  NullSink sink;
  DeviceFrameSource source(sink);
  for (auto _ : state) {
    for (std::size_t at = 0; at < b.size(); at += kChunk) source.consume(b.subspan(at, std::min(kChunk, b.size() - at)), 1);
  }
  benchmark::DoNotOptimize(sink.frames);
  if (source.counters().invalid != 0) state.SkipWithError("invalid frames");
  finish(state);
}
BENCHMARK(BM_DeviceFrameSource);

}  // namespace

BENCHMARK_MAIN();
