// Recorder and replayer throughput on real frames (data/trc/btk/Gait.trc, 33 markers, through
// FileFrameSource). Figures go to docs/recording.md:
//   build/bench/bench_recorder --benchmark_counters_tabular=true
// BM_WriterAppend: decode + frame + CRC + buffered write; write() + fdatasync every 1920 frames
// (one second of 64 sessions at 30 Hz).
// BM_RecorderEndToEnd: Publisher -> inproc -> SessionRecorder in one thread, S sessions interleaved.
// BM_ReplayMax: SessionReplayer --max from a recorded file to a Publisher drained by a subscriber.
#include <benchmark/benchmark.h>

#include <atomic>
#include <filesystem>
#include <thread>
#include <unistd.h>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/replay/SessionFile.h"
#include "aspace/replay/SessionRecorder.h"
#include "aspace/replay/SessionReplayer.h"
#include "aspace/replay/SessionWriter.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/StatefulPublisher.h"
#include "aspace/stream/Topic.h"

namespace {
using namespace aspace;

const acquisition::FileFrameSource& gait() {
  static const acquisition::FileFrameSource source(acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/btk/Gait.trc"));
  return source;
}

std::string scratch(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("aspace_bench_" + std::to_string(::getpid()) + "_" + name)).string();
}

void BM_WriterAppend(benchmark::State& state) {
  const std::string path = scratch("writer.asr");
  std::filesystem::remove(path);
  replay::SessionWriter writer(path, replay::WriterOptions{true, true});
  proto::MarkerFrame frame;
  gait().fill(0, 0, frame);
  frame.set_session("s0");
  stream::WireCodec::stamp(frame);
  const std::string topic = stream::Topic::build(stream::TopicKind::Frames, "s0");
  stream::WireCodec codec;
  stream::Envelope env;
  std::string payload;
  std::uint64_t k = 0;
  std::int64_t t = 1;
  for (auto _ : state) {
    gait().fill(static_cast<int>(k % gait().framesPerPass()), 0, frame);
    frame.set_sequence(k++);
    frame.SerializeToString(&payload);
    codec.decode(topic, payload, env);
    writer.appendMessage(t, topic, payload, env);
    t += 33'333'333;
    if (k % 1920 == 0) writer.flush();
  }
  writer.close();
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(k), benchmark::Counter::kIsRate);
  state.counters["bytes_per_frame"] = static_cast<double>(std::filesystem::file_size(path)) / static_cast<double>(k);
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriterAppend)->UseRealTime();

void BM_RecorderEndToEnd(benchmark::State& state) {
  const int sessions = static_cast<int>(state.range(0));
  const std::string path = scratch("rec" + std::to_string(sessions) + ".asr");
  std::filesystem::remove(path);
  zmq::context_t context(1);
  stream::Publisher publisher(context, "inproc://bench_rec", stream::PublisherOptions{1'000'000, 0});
  replay::RecorderOptions options;
  options.endpoints = {"inproc://bench_rec"};
  options.overwrite = true;
  options.receive_hwm = 1'000'000;
  replay::SessionRecorder recorder(context, path, options);
  while (publisher.pollSubscriptions(10) == 0) {
  }
  std::vector<proto::MarkerFrame> frames(sessions);
  for (int s = 0; s < sessions; ++s) frames[s].set_session("s" + std::to_string(s));
  std::uint64_t tick = 0, sent = 0;
  for (auto _ : state) {
    // One batch: 30 ticks (1 s at 30 Hz) of every session, then drain.
    for (int i = 0; i < 30; ++i, ++tick)
      for (auto& f : frames) {
        const std::string session = f.session();
        gait().fill(static_cast<int>(tick % gait().framesPerPass()), 0, f);
        f.set_session(session);
        f.set_sequence(tick);
        publisher.publish(f);
        ++sent;
      }
    while (recorder.counters().recorded < sent) recorder.step(10);
  }
  recorder.close();
  const double frames_recorded = static_cast<double>(recorder.writer().statistics().totalFrames());
  state.counters["frames_per_s"] = benchmark::Counter(frames_recorded, benchmark::Counter::kIsRate);
  state.counters["bytes_per_frame"] = static_cast<double>(std::filesystem::file_size(path)) / frames_recorded;
  state.counters["lost"] = static_cast<double>(sent - recorder.counters().recorded);
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecorderEndToEnd)->Arg(1)->Arg(8)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReplayMax(benchmark::State& state) {
  const int sessions = static_cast<int>(state.range(0));
  const std::string path = scratch("replay" + std::to_string(sessions) + ".asr");
  std::filesystem::remove(path);
  {
    replay::SessionWriter writer(path, replay::WriterOptions{true, false});
    stream::WireCodec codec;
    stream::Envelope env;
    std::string payload;
    for (int s = 0; s < sessions; ++s) {
      auto info = gait().sessionInfo("s" + std::to_string(s), false);
      stream::WireCodec::stamp(info);
      info.SerializeToString(&payload);
      const std::string topic = stream::Topic::build(stream::TopicKind::Session, info.session());
      codec.decode(topic, payload, env);
      writer.appendMessage(1, topic, payload, env);
    }
    proto::MarkerFrame f;
    for (int k = 0; k < 3000 / sessions * 1; ++k)
      for (int s = 0; s < sessions; ++s) {
        gait().fill(k % gait().framesPerPass(), 0, f);
        f.set_session("s" + std::to_string(s));
        f.set_sequence(static_cast<std::uint64_t>(k));
        stream::WireCodec::stamp(f);
        f.SerializeToString(&payload);
        const std::string topic = stream::Topic::build(stream::TopicKind::Frames, f.session());
        codec.decode(topic, payload, env);
        writer.appendMessage(2 + k * 33'333'333LL, topic, payload, env);
      }
  }
  replay::SessionFile file(path);
  zmq::context_t context(1);
  stream::StatefulPublisher bus(context, "inproc://bench_replay", "", stream::PublisherOptions{1'000'000, 0});
  stream::Publisher& publisher = bus.publisher();
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> received{0};
  std::thread drain([&] {
    zmq::socket_t sub(context, zmq::socket_type::sub);
    sub.set(zmq::sockopt::rcvhwm, 1'000'000);
    sub.connect("inproc://bench_replay");
    sub.set(zmq::sockopt::subscribe, "");
    zmq::message_t m;
    while (!done.load()) {
      if (sub.recv(m, zmq::recv_flags::dontwait)) {
        if (!m.more()) received.fetch_add(1);
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      }
    }
  });
  while (publisher.pollSubscriptions(10) == 0) {
  }
  replay::ReplayOptions options;
  options.max = true;
  std::uint64_t frames = 0;
  for (auto _ : state) {
    replay::SessionReplayer replayer(file, options);
    frames += replayer.run(bus).frames;
  }
  done = true;
  drain.join();
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  std::filesystem::remove(path);
}
BENCHMARK(BM_ReplayMax)->Arg(1)->Arg(8)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
