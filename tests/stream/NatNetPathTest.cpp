// The NatNet path over real UDP loopback: a NatNetServer (what `aspace natnet-serve` runs) serving
// a real walk, a NatNetFrameSource pumped into SessionPublisher -> StatefulPublisher -> a
// Subscriber over TCP loopback, exactly the calls CaptureLoop makes. Multicast and unicast; every
// frame arrives once, in order, with the recording's positions bit for bit (Motive's Y-up
// convention: the CMU walk is Y up already); a restart of the server is survived, with the time
// from the new server's start to the first frame it delivers measured; a server that never answers
// leaves the source waiting, not failing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/acquisition/natnet/NatNetFrameSource.h"
#include "aspace/acquisition/natnet/NatNetServer.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/SessionPublisher.h"
#include "aspace/stream/StatefulPublisher.h"
#include "aspace/stream/Subscriber.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::acquisition::natnet;
using ::testing::HasSubstr;

namespace {

const std::string kWalk = std::string(ASPACE_DATA_DIR) + "/amc/cmu/35_01.amc";

// Two UDP ports on loopback that were free just now (command and data port of one server).
std::pair<std::uint16_t, std::uint16_t> freeUdpPorts() {
  UdpSocket a, b;
  a.bind(Ipv4Endpoint::parse("127.0.0.1", 0));
  b.bind(Ipv4Endpoint::parse("127.0.0.1", 0));
  return {a.localEndpoint().port, b.localEndpoint().port};
}

// A server on its own thread until stopped (or the take ends).
struct ServerThread {
  std::atomic<bool> stop{false};
  std::atomic<std::int64_t> started_ns{0};
  NatNetServerCounters counters;
  std::thread thread;
  ServerThread(const acquisition::Recording& rec, NatNetServerOptions options) {
    std::atomic<bool> ready{false};
    std::string error;
    thread = std::thread([&, rec, options] {
      try {
        NatNetServer server(rec, options);
        started_ns = stream::MonotonicClock::nowNs();
        ready = true;
        counters = server.run([this] { return stop.load(); });
      } catch (const std::exception& e) {
        error = e.what();
        ready = true;
      }
    });
    while (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (!error.empty()) throw std::runtime_error(error);
  }
  ~ServerThread() { finish(); }
  void finish() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
};

struct Bus {
  zmq::context_t ctx{1};
  stream::StatefulPublisher bus{ctx, "tcp://127.0.0.1:0", ""};
  stream::Subscriber sub{ctx};
  stream::SessionPublisher sink{bus, "natnet", 5};
  Bus() {
    sub.connect(bus.publisher().endpoint());
    sub.subscribe("");
    for (int i = 0; i < 100 && bus.publisher().counters().subscriptions == 0; ++i) bus.publisher().pollSubscriptions(20);
  }
};

struct Received {
  std::vector<proto::SessionInfo> infos;
  std::vector<proto::MarkerFrame> frames;
};

// Pumps the source (as CaptureLoop does, 20 ms slices) and collects what the bus carries, until
// `done` or the deadline.
Received pumpUntil(NatNetFrameSource& source, Bus& net, double seconds, const std::function<bool(const Received&)>& done) {
  Received r;
  const std::int64_t end = stream::MonotonicClock::nowNs() + static_cast<std::int64_t>(seconds * 1e9);
  stream::Envelope env;
  while (stream::MonotonicClock::nowNs() < end && !done(r)) {
    source.pump(net.sink, 20);
    while (net.sub.receive(env, 0) == stream::ReceiveStatus::Message) {
      if (auto* f = std::get_if<proto::MarkerFrame>(&env.message)) r.frames.push_back(*f);
      if (auto* i = std::get_if<proto::SessionInfo>(&env.message)) r.infos.push_back(*i);
    }
  }
  return r;
}

NatNetSourceOptions clientOptions(std::uint16_t command_port) {
  NatNetSourceOptions o;
  o.server = Ipv4Endpoint::parse("127.0.0.1", command_port);
  o.local_interface = "127.0.0.1";
  return o;
}

void expectWholeWalk(const Received& r, const acquisition::FileFrameSource& file, const std::string& asset) {
  ASSERT_FALSE(r.infos.empty());
  const proto::SessionInfo* described = nullptr;
  for (const auto& i : r.infos)
    if (i.labels_size() > 0) described = &i;
  ASSERT_NE(described, nullptr);
  ASSERT_EQ(described->labels_size(), static_cast<int>(file.resampled().labels.size()));
  EXPECT_EQ(described->labels(0), asset + ":" + file.resampled().labels[0]);
  EXPECT_EQ(described->rate_hz(), 30.0);
  EXPECT_EQ(described->subject(), asset);
  EXPECT_EQ(described->source_state(), proto::SOURCE_CONNECTED);
  ASSERT_EQ(static_cast<int>(r.frames.size()), file.framesPerPass());
  proto::MarkerFrame expected;
  for (int k = 0; k < file.framesPerPass(); ++k) {
    const proto::MarkerFrame& f = r.frames[k];
    file.fill(k, 0, expected);
    ASSERT_EQ(f.sequence(), static_cast<std::uint64_t>(k));
    EXPECT_EQ(f.source_frame(), k + 1);
    EXPECT_EQ(f.time_s(), expected.time_s());
    ASSERT_EQ(f.xyz_size(), expected.xyz_size());
    for (int j = 0; j < f.xyz_size(); ++j) {
      if (!expected.missing(j / 3)) {
        ASSERT_EQ(f.xyz(j), expected.xyz(j)) << "frame " << k << " value " << j;
      }
    }
    for (int m = 0; m < f.missing_size(); ++m) EXPECT_EQ(f.missing(m), expected.missing(m));
    EXPECT_GT(f.latency().arrived_ns(), 0);
    EXPECT_LE(f.capture_ns(), f.latency().arrived_ns());
    EXPECT_GE(f.latency().published_ns(), f.latency().arrived_ns());
  }
}

}  // namespace

TEST(NatNetPath, AWalkServedMulticastArrivesWholeAndInOrder) {
  const auto rec = acquisition::readRecording(kWalk);
  const acquisition::FileFrameSource file(rec, 30.0);
  const auto udp_ports = freeUdpPorts();  // not a structured binding: clang 14 cannot capture one
  const std::uint16_t cmd = udp_ports.first, data = udp_ports.second;
  NatNetServerOptions so;
  so.command_port = cmd, so.data_port = data, so.rate_hz = 30, so.speed = 8, so.wait_client_s = 5;
  ServerThread server(rec, so);
  Bus net;
  NatNetFrameSource source(clientOptions(cmd));
  const Received r = pumpUntil(source, net, 10, [&](const Received& got) {
    return static_cast<int>(got.frames.size()) >= file.framesPerPass();
  });
  expectWholeWalk(r, file, "35_01");
  EXPECT_THAT(source.dataPath(), HasSubstr("239.255.42.99:" + std::to_string(data) + " (multicast)"));
  EXPECT_EQ(source.counters().gaps, 0u);
  EXPECT_EQ(source.counters().errors, 0u);
  EXPECT_GT(source.receiveBufferBytes(), 0);
  EXPECT_GT(source.client().transitNs(), 0) << "echoes answered: a round trip is known";
}

TEST(NatNetPath, AWalkServedUnicastArrivesWholeAndInOrder) {
  const auto rec = acquisition::readRecording(kWalk);
  const acquisition::FileFrameSource file(rec, 30.0);
  const auto udp_ports = freeUdpPorts();  // not a structured binding: clang 14 cannot capture one
  const std::uint16_t cmd = udp_ports.first, data = udp_ports.second;
  NatNetServerOptions so;
  so.command_port = cmd, so.data_port = data, so.rate_hz = 30, so.speed = 8, so.wait_client_s = 5, so.multicast = false;
  ServerThread server(rec, so);
  Bus net;
  // Keep-alives (sent from both sockets) many times during the walk, not once a second: a server
  // that took the data socket's keep-alives for a second client would send every frame twice.
  NatNetSourceOptions o = clientOptions(cmd);
  o.client.keepalive_interval_s = 0.02;
  NatNetFrameSource source(o);
  const Received r = pumpUntil(source, net, 10, [&](const Received& got) {
    return static_cast<int>(got.frames.size()) >= file.framesPerPass();
  });
  expectWholeWalk(r, file, "35_01");
  EXPECT_THAT(source.dataPath(), HasSubstr("unicast"));
  EXPECT_EQ(source.client().counters().duplicates, 0u);
  EXPECT_EQ(source.client().counters().timeline_restarts, 0u);
  EXPECT_EQ(source.counters().gaps, 0u);
}

TEST(NatNetPath, AServerRestartIsRecoveredWithinASecond) {
  const auto rec = acquisition::readRecording(kWalk);
  for (const bool multicast : {true, false}) {
    SCOPED_TRACE(multicast ? "multicast" : "unicast");
    const auto udp_ports = freeUdpPorts();  // not a structured binding: clang 14 cannot capture one
    const std::uint16_t cmd = udp_ports.first, data = udp_ports.second;
    NatNetServerOptions so;
    so.command_port = cmd, so.data_port = data, so.rate_hz = 120, so.loop = true, so.multicast = multicast;
    auto server = std::make_unique<ServerThread>(rec, so);
    Bus net;
    NatNetFrameSource source(clientOptions(cmd));
    const Received before = pumpUntil(source, net, 5, [](const Received& got) { return got.frames.size() >= 60; });
    ASSERT_GE(before.frames.size(), 60u);
    // Motive is closed, and started again 0.8 s later: its frame numbers begin again.
    server->finish();
    const std::int64_t stopped = stream::MonotonicClock::nowNs();
    const Received gap = pumpUntil(source, net, 0.8, [](const Received&) { return false; });
    server = std::make_unique<ServerThread>(rec, so);
    const std::int64_t restarted = server->started_ns;
    const Received after = pumpUntil(source, net, 3, [](const Received& got) { return !got.frames.empty(); });
    ASSERT_FALSE(after.frames.empty()) << "no frame within 3 s of the restart";
    const double recovery_s = (after.frames.front().latency().published_ns() - restarted) * 1e-9;
    std::printf("[ measure  ] %s server restart: down %.3f s; first frame on the bus %.3f s after the new server started\n",
                multicast ? "multicast" : "unicast", (restarted - stopped) * 1e-9, recovery_s);
    EXPECT_LT(recovery_s, 1.0);
    EXPECT_EQ(after.frames.front().pass(), 1u) << "the new server's timeline is a new pass";
    EXPECT_EQ(after.frames.front().sequence(), before.frames.size() + gap.frames.size()) << "no bus-level gap";
    // The bus heard the disconnection, then the reconnection.
    std::vector<proto::SourceState> states;
    for (const Received* r : {&gap, &after})
      for (const auto& i : r->infos)
        if (states.empty() || states.back() != i.source_state()) states.push_back(i.source_state());
    EXPECT_EQ(states, (std::vector<proto::SourceState>{proto::SOURCE_DISCONNECTED, proto::SOURCE_CONNECTED}));
    EXPECT_EQ(source.client().counters().reconnects, 1u);
    EXPECT_EQ(source.client().counters().timeline_restarts, 1u);
  }
}

TEST(NatNetPath, AnAbsentServerLeavesTheSourceWaiting) {
  const auto udp_ports = freeUdpPorts();  // not a structured binding: clang 14 cannot capture one
  const std::uint16_t cmd = udp_ports.first, data = udp_ports.second;
  (void)data;
  Bus net;
  NatNetFrameSource source(clientOptions(cmd));
  const Received r = pumpUntil(source, net, 0.6, [](const Received&) { return false; });
  ASSERT_FALSE(r.infos.empty());
  EXPECT_EQ(r.infos.front().source_state(), proto::SOURCE_DISCONNECTED);
  EXPECT_EQ(r.infos.front().source_detail(), "waiting for NatNet server 127.0.0.1:" + std::to_string(cmd));
  EXPECT_TRUE(r.frames.empty());
  EXPECT_FALSE(source.client().connected());
}
}  // namespace ASPACE_TEST_FILE
