// Baseline for the online stage's added latency: a bare two-hop ZeroMQ relay on TCP loopback,
//   sender PUB -> [relay process: SUB -> zmq::proxy -> PUB] -> receiver SUB,
// carrying messages of the size of a real MarkerFrame (subject01_walk1.trc, 41 markers). The relay
// runs in its own process, as the online stage will; sender and receiver share this process so
// both timestamps come from one monotonic clock. Latency = receive time - send time, per message.
// BM_Relay30Hz paces messages at 30 Hz (the pipeline's case: sparse traffic is slower than
// back-to-back); BM_RelayBackToBack sends the next message as soon as the previous one arrived;
// BM_OneHop30Hz is the direct PUB -> SUB path for reference.
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "LoopbackPorts.h"
#include "RelayProcess.h"

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Pacer.h"
#include "aspace/stream/WireCodec.h"

using aspace::stream::MonotonicClock;

namespace {

int freePort() { return aspace::bench::freeLoopbackPort(); }
std::string endpoint(int port) { return aspace::bench::loopbackEndpoint(port); }

/// Serialized size of a real frame: the payload size every benchmark message has.
std::size_t markerFramePayloadSize() {
  const aspace::acquisition::FileFrameSource source(
      aspace::acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc"));
  aspace::proto::MarkerFrame frame;
  source.fill(10, 0, frame);
  frame.set_session("subject01_walk1");
  frame.set_sequence(123456);
  frame.set_epoch(1797147828345228608ull);
  frame.set_capture_ns(MonotonicClock::nowNs());
  frame.mutable_latency()->set_capture_ns(frame.capture_ns());
  frame.mutable_latency()->set_published_ns(frame.capture_ns());
  aspace::stream::WireCodec::stamp(frame);
  return frame.ByteSizeLong();
}

void report(benchmark::State& state, std::vector<double>& latencies_us, std::size_t payload) {
  std::sort(latencies_us.begin(), latencies_us.end());
  auto at = [&](double q) { return latencies_us[std::min(latencies_us.size() - 1, std::size_t(q * latencies_us.size()))]; };
  state.counters["p50_us"] = at(0.50);
  state.counters["p90_us"] = at(0.90);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = latencies_us.back();
  state.counters["payload_B"] = double(payload);
  state.counters["messages"] = double(latencies_us.size());
}

/// hops: 1 = sender PUB -> receiver SUB; 2 = through the relay process.
void runPath(benchmark::State& state, int hops, double rate_hz) {
  const std::size_t payload_size = markerFramePayloadSize();
  const int send_port = freePort();
  int receive_port = send_port;
  pid_t relay = -1;
  if (hops == 2) {
    receive_port = freePort();
    relay = aspace::bench::startRelay(send_port, receive_port);
  }
  {
    zmq::context_t context(1);
    zmq::socket_t pub(context, zmq::socket_type::pub);
    zmq::socket_t sub(context, zmq::socket_type::sub);
    pub.set(zmq::sockopt::linger, 0);
    sub.set(zmq::sockopt::linger, 0);
    pub.bind(endpoint(send_port));
    sub.set(zmq::sockopt::subscribe, "frames/");
    sub.connect(endpoint(receive_port));
    const std::string topic = "frames/subject01_walk1";
    std::string payload(payload_size, '\x5a');
    zmq::message_t got_topic, got_payload;
    // Warm up until both hops are connected (slow joiner), then drain.
    for (int tries = 0; tries < 500; ++tries) {
      pub.send(zmq::buffer(topic), zmq::send_flags::sndmore);
      pub.send(zmq::buffer(payload));
      zmq::pollitem_t item{sub.handle(), 0, ZMQ_POLLIN, 0};
      if (zmq::poll(&item, 1, std::chrono::milliseconds(20)) > 0) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    while (sub.recv(got_topic, zmq::recv_flags::dontwait)) (void)sub.recv(got_payload);

    std::vector<double> latencies_us;
    aspace::stream::Pacer pacer(rate_hz > 0 ? rate_hz : 1.0);
    pacer.start(MonotonicClock::nowNs() + 10'000'000);
    std::uint64_t k = 0;
    for (auto _ : state) {
      if (rate_hz > 0) {
        state.PauseTiming();
        pacer.sleepUntilDue(k++);
        state.ResumeTiming();
      }
      const std::int64_t sent_ns = MonotonicClock::nowNs();
      std::memcpy(payload.data(), &sent_ns, sizeof sent_ns);
      pub.send(zmq::buffer(topic), zmq::send_flags::sndmore);
      pub.send(zmq::buffer(payload));
      if (!sub.recv(got_topic) || !sub.recv(got_payload)) {
        state.SkipWithError("receive failed");
        break;
      }
      std::int64_t stamp = 0;
      std::memcpy(&stamp, got_payload.data(), sizeof stamp);
      latencies_us.push_back((MonotonicClock::nowNs() - stamp) / 1e3);
    }
    if (!latencies_us.empty()) report(state, latencies_us, payload_size + topic.size());
  }
  if (relay > 0) aspace::bench::stopRelay(relay);
}

void BM_Relay30Hz(benchmark::State& state) { runPath(state, 2, 30.0); }
void BM_OneHop30Hz(benchmark::State& state) { runPath(state, 1, 30.0); }
void BM_RelayBackToBack(benchmark::State& state) { runPath(state, 2, 0.0); }

}  // namespace

// 30 Hz runs: 900 messages = 30 s each.
BENCHMARK(BM_Relay30Hz)->Iterations(900)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_OneHop30Hz)->Iterations(900)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_RelayBackToBack)->Iterations(20000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_MAIN();
