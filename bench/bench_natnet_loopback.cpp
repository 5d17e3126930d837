// Frames lost on the NatNet path at Motive-like rates: a NatNetServer (what `aspace natnet-serve`
// runs) streams a real recording (data/c3d/btk/PiG_Motion-FlatFoot-Full.c3d, its first MARKERS
// markers, resampled to RATE Hz, looping) over UDP loopback for SECONDS; a NatNetFrameSource is
// pumped as CaptureLoop pumps it into SessionPublisher -> ZeroMQ PUB; a SUB on another thread
// counts what arrives. Reports frames sent, frames the source saw and published, the server's
// frame-number gaps the source counted, and bus sequence gaps at the subscriber, plus the
// server's worst lateness and the per-frame arrival -> published latency.
// Usage: bench_natnet_loopback [SECONDS=60] [RATE=240] [MARKERS=60] [multicast|unicast]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "aspace/acquisition/RecordingReader.h"
#include "aspace/acquisition/natnet/NatNetEncoder.h"
#include "aspace/acquisition/natnet/NatNetFrameSource.h"
#include "aspace/acquisition/natnet/NatNetServer.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/SessionPublisher.h"
#include "aspace/stream/StatefulPublisher.h"
#include "aspace/stream/Subscriber.h"

using namespace aspace;
using namespace aspace::acquisition::natnet;

namespace {
double percentile(std::vector<std::int64_t> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return double(v[std::min(v.size() - 1, std::size_t(p * double(v.size())))]) / 1000.0;
}
}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const double rate = argc > 2 ? std::atof(argv[2]) : 240.0;
  const int markers = argc > 3 ? std::atoi(argv[3]) : 60;
  const bool multicast = !(argc > 4 && std::string(argv[4]) == "unicast");
  const auto rec = acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/c3d/btk/PiG_Motion-FlatFoot-Full.c3d");

  UdpSocket probe_a, probe_b;  // two free ports
  probe_a.bind(Ipv4Endpoint::parse("127.0.0.1", 0));
  probe_b.bind(Ipv4Endpoint::parse("127.0.0.1", 0));
  NatNetServerOptions so;
  so.command_port = probe_a.localEndpoint().port;
  so.data_port = probe_b.localEndpoint().port;
  probe_a.close();
  probe_b.close();
  so.rate_hz = rate;
  so.loop = true;
  so.max_markers = markers;
  so.multicast = multicast;
  so.wait_client_s = 10;
  std::atomic<bool> stop_server{false};
  NatNetServerCounters served;
  NatNetServer server(rec, so);
  std::thread server_thread([&] { served = server.run([&] { return stop_server.load(); }); });

  zmq::context_t ctx(1);
  stream::StatefulPublisher bus(ctx, "tcp://127.0.0.1:0", "");
  std::atomic<bool> stop_sub{false};
  std::atomic<std::uint64_t> received{0};
  stream::SequenceTracker sequences;
  std::vector<std::int64_t> to_published, to_received;  // written by the subscriber thread only
  to_published.reserve(static_cast<std::size_t>(seconds * rate * 1.1) + 1000);
  to_received.reserve(to_published.capacity());
  std::thread sub_thread([&] {
    stream::Subscriber sub(ctx);
    sub.connect(bus.publisher().endpoint());
    sub.subscribe(stream::Topic::prefix(stream::TopicKind::Frames));
    stream::Envelope env;
    while (!stop_sub) {
      if (sub.receive(env, 50) != stream::ReceiveStatus::Message) continue;
      if (auto* f = std::get_if<proto::MarkerFrame>(&env.message)) {
        sequences.observe(f->session(), f->epoch(), f->sequence());
        to_published.push_back(f->latency().published_ns() - f->latency().arrived_ns());
        to_received.push_back(stream::MonotonicClock::nowNs() - f->latency().arrived_ns());
        ++received;
      }
    }
  });
  for (int i = 0; i < 200 && bus.publisher().counters().subscriptions == 0; ++i) bus.publisher().pollSubscriptions(10);

  stream::SessionPublisher sink(bus, "natnet", 1);
  NatNetSourceOptions o;
  o.server = Ipv4Endpoint::parse("127.0.0.1", so.command_port);
  o.local_interface = "127.0.0.1";
  NatNetFrameSource source(o);
  std::uint64_t last = 0;
  const std::int64_t end = stream::MonotonicClock::nowNs() + static_cast<std::int64_t>(seconds * 1e9);
  while (stream::MonotonicClock::nowNs() < end) {
    source.pump(sink, 20);
    if (sink.framesPublished() != last) {
      last = sink.framesPublished();
      bus.serve(0);
    }
  }
  stop_server = true;
  server_thread.join();
  // What is still in flight arrives.
  const std::int64_t drain_end = stream::MonotonicClock::nowNs() + 300'000'000;
  while (stream::MonotonicClock::nowNs() < drain_end) source.pump(sink, 20);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  stop_sub = true;
  sub_thread.join();

  FrameOfData one;
  server.frame(0, 0, one);
  std::vector<std::uint8_t> packet;
  NatNetEncoder(so.version).encodeFrame(one, packet);
  const auto& c = source.client().counters();
  const auto* seq = sequences.stats("natnet");
  std::printf("NatNet over UDP loopback (%s), %.0f Hz, %d markers (%s), %.0f s; frame packet %zu bytes\n",
              multicast ? "multicast" : "unicast", rate, static_cast<int>(server.labels().size()), rec.file.c_str(), seconds,
              packet.size());
  std::printf("server: frames sent %llu, send failures %llu, max lateness %.1f ms\n", (unsigned long long)served.frames_sent,
              (unsigned long long)served.send_failures, served.max_late_ns / 1e6);
  std::printf("source: frames seen %llu, published %llu, early (before definitions) %llu, gaps %llu (%llu frames lost), "
              "malformed %llu, socket errors %llu, receive buffer %d bytes\n",
              (unsigned long long)c.frames_seen, (unsigned long long)c.frames, (unsigned long long)c.frames_early,
              (unsigned long long)c.gaps, (unsigned long long)c.frames_lost, (unsigned long long)c.malformed,
              (unsigned long long)(source.counters().errors - c.malformed), source.receiveBufferBytes());
  std::printf("subscriber: received %llu, bus gaps %llu (%llu lost)\n", (unsigned long long)received.load(),
              (unsigned long long)(seq ? seq->gaps : 0), (unsigned long long)(seq ? seq->lost : 0));
  // Frames the server sent that the source never saw (a duplicate is seen but not published).
  const std::uint64_t distinct = c.frames_seen - c.duplicates;
  const std::uint64_t lost = served.frames_sent > distinct ? served.frames_sent - distinct : 0;
  std::printf("duplicates dropped %llu, timeline restarts %llu\n", (unsigned long long)c.duplicates,
              (unsigned long long)c.timeline_restarts);
  std::printf("lost between server and source: %llu of %llu (%.4f %%)\n", (unsigned long long)lost,
              (unsigned long long)served.frames_sent, served.frames_sent ? 100.0 * double(lost) / double(served.frames_sent) : 0.0);
  std::printf("arrival -> published: median %.1f us, p99 %.1f us, max %.1f us; arrival -> SUB received: median %.1f us, "
              "p99 %.1f us\n",
              percentile(to_published, 0.5), percentile(to_published, 0.99), percentile(to_published, 1.0),
              percentile(to_received, 0.5), percentile(to_received, 0.99));
  return lost == 0 && c.gaps == 0 && c.duplicates == 0 && received.load() == served.frames_sent &&
                 (seq ? seq->gaps : 0) == 0
             ? 0
             : 2;
}
