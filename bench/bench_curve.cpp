// What CURVE costs (issue 20): the same real MarkerFrame (subject01_walk1.trc, 41 markers) sent
// PUB -> SUB over TCP loopback through the house's Publisher and Subscriber, on a plain pair and on
// a CURVE pair (server key pair, client key pair, ZAP allow-list), interleaved message by message
// in one run so both see the same machine load. Latency = receive time - capture_ns, one monotonic
// clock. Counters: plain_p50_us, curve_p50_us and their ratio (target <= 1.2), p99 too.
// BM_CurveVsPlain100Hz paces each pair at 100 Hz (sparse traffic, as the pipeline's);
// BM_CurveVsPlainBackToBack sends the next message when the previous one arrived.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "LoopbackPorts.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Pacer.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/Subscriber.h"
#include "aspace/stream/TransportSecurity.h"

using aspace::stream::MonotonicClock;

namespace {

aspace::proto::MarkerFrame realFrame() {
  const aspace::acquisition::FileFrameSource source(
      aspace::acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc"));
  aspace::proto::MarkerFrame frame;
  source.fill(10, 0, frame);
  frame.set_session("subject01_walk1");
  frame.set_epoch(1797147828345228608ull);
  return frame;
}

struct Pair {
  std::unique_ptr<aspace::stream::Publisher> publisher;
  std::unique_ptr<aspace::stream::Subscriber> subscriber;
  std::vector<double> latencies_us;
};

Pair makePair(zmq::context_t& context) {
  Pair p;
  const int port = aspace::bench::freeLoopbackPort();
  p.publisher = std::make_unique<aspace::stream::Publisher>(context, aspace::bench::loopbackEndpoint(port),
                                                            aspace::stream::PublisherOptions{10000, 0});
  p.subscriber = std::make_unique<aspace::stream::Subscriber>(context);
  p.subscriber->subscribe("frames/");
  p.subscriber->connect(aspace::bench::loopbackEndpoint(port));
  return p;
}

// Sends one frame and waits for it; false when it did not arrive within 1 s.
bool roundTrip(Pair& p, aspace::proto::MarkerFrame& frame, std::uint64_t sequence, bool keep) {
  frame.set_sequence(sequence);
  frame.set_capture_ns(MonotonicClock::nowNs());
  p.publisher->publish(frame);
  aspace::stream::Envelope envelope;
  if (p.subscriber->receive(envelope, 1000) != aspace::stream::ReceiveStatus::Message) return false;
  const auto& got = std::get<aspace::proto::MarkerFrame>(envelope.message);
  if (keep) p.latencies_us.push_back((MonotonicClock::nowNs() - got.capture_ns()) / 1e3);
  return true;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * v.size()))];
}

void run(benchmark::State& state, double rate_hz) {
  zmq::context_t context(1);
  auto frame = realFrame();
  Pair plain = makePair(context);  // made before CURVE is installed: a plain pair
  const auto server = aspace::stream::CurveKeys::generate();
  aspace::stream::CurveSettings settings;
  settings.own = server;
  settings.server_key = server.public_key;
  settings.allowed = {server.public_key};  // the client below is this process, with the same pair
  aspace::stream::TransportSecurity security(&context, settings);
  Pair curve = makePair(context);
  // Slow joiner: until each pair delivers.
  for (Pair* p : {&plain, &curve}) {
    bool up = false;
    for (int tries = 0; tries < 100 && !up; ++tries) up = roundTrip(*p, frame, tries, false);
    if (!up) {
      state.SkipWithError("a pair never connected");
      return;
    }
  }
  aspace::stream::Pacer pacer(rate_hz > 0 ? 2 * rate_hz : 1.0);
  pacer.start(MonotonicClock::nowNs() + 10'000'000);
  std::uint64_t k = 0, sequence = 1000;
  for (auto _ : state) {
    // Alternate which goes first, so neither always follows the other's wake-up.
    Pair& a = (k % 2 == 0) ? plain : curve;
    Pair& b = (k % 2 == 0) ? curve : plain;
    for (Pair* p : {&a, &b}) {
      if (rate_hz > 0) pacer.sleepUntilDue(k++);
      else ++k;
      if (!roundTrip(*p, frame, ++sequence, true)) {
        state.SkipWithError("a frame was lost");
        return;
      }
    }
  }
  state.counters["plain_p50_us"] = quantile(plain.latencies_us, 0.5);
  state.counters["curve_p50_us"] = quantile(curve.latencies_us, 0.5);
  state.counters["ratio_p50"] = quantile(curve.latencies_us, 0.5) / quantile(plain.latencies_us, 0.5);
  state.counters["plain_p99_us"] = quantile(plain.latencies_us, 0.99);
  state.counters["curve_p99_us"] = quantile(curve.latencies_us, 0.99);
  state.counters["payload_B"] = double(frame.ByteSizeLong());
  state.counters["messages_each"] = double(plain.latencies_us.size());
}

void BM_CurveVsPlain100Hz(benchmark::State& state) { run(state, 100.0); }
void BM_CurveVsPlainBackToBack(benchmark::State& state) { run(state, 0.0); }

}  // namespace

// 1000 pairs at 100 Hz each: 10 s.
BENCHMARK(BM_CurveVsPlain100Hz)->Iterations(1000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_CurveVsPlainBackToBack)->Iterations(20000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_MAIN();
