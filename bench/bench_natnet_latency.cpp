// Added latency of the NatNet path against the USB path, side by side in one run: the same walk
// (data/trc/opensim/subject01_walk1.trc, 41 markers, 30 Hz) as NatNet 3.0 FrameOfData packets and
// as framed USB device messages; frame i goes through one path, then through the other, so the
// machine's noise falls on both alike. Each figure runs from the packet's arrival (NatNet: the
// timestamp taken as recvfrom returns, latency.arrived_ns; USB: transfer completion, capture_ns)
// to the frame being handed to ZeroMQ (latency.published_ns), and on to a SUB socket on TCP
// loopback. The NatNet path is measured twice: the datagram handed to NatNetClient::consume in
// process (the USB bench's shape: DeviceFrameSource::consume), and sent over a real UDP loopback
// socket into NatNetFrameSource::pump (adding the kernel and the poll wake-up, from sendto).
// Frames are paced at 1 kHz so each is measured on its own.
// Usage: bench_natnet_latency [FRAMES]   (default 3000)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "aspace/acquisition/DeviceFrameEncoder.h"
#include "aspace/acquisition/DeviceFrameSource.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/acquisition/natnet/NatNetClient.h"
#include "aspace/acquisition/natnet/NatNetEncoder.h"
#include "aspace/acquisition/natnet/NatNetFrameSource.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/SessionPublisher.h"
#include "aspace/stream/StatefulPublisher.h"
#include "aspace/stream/Subscriber.h"

using namespace aspace;
using namespace aspace::acquisition::natnet;

namespace {

double percentile(std::vector<std::int64_t> v, double p) {
  std::sort(v.begin(), v.end());
  return double(v[std::min(v.size() - 1, std::size_t(p * double(v.size())))]) / 1000.0;
}
void report(const char* what, const std::vector<std::int64_t>& ns) {
  std::printf("%-46s n=%zu  median %.1f us  p90 %.1f us  p99 %.1f us  max %.1f us\n", what, ns.size(), percentile(ns, 0.5),
              percentile(ns, 0.9), percentile(ns, 0.99), percentile(ns, 1.0));
}

struct Path {
  zmq::context_t& ctx;
  stream::StatefulPublisher bus{ctx, "tcp://127.0.0.1:0", ""};
  stream::Subscriber sub{ctx};
  stream::SessionPublisher sink;
  Path(zmq::context_t& c, const std::string& session) : ctx(c), sink(bus, session, 1) {
    sub.connect(bus.publisher().endpoint());
    sub.subscribe(stream::Topic::prefix(stream::TopicKind::Frames));
    for (int i = 0; i < 200 && bus.publisher().counters().subscriptions == 0; ++i) bus.publisher().pollSubscriptions(10);
  }
  // The frame the last call published, received by the SUB socket.
  bool receive(proto::MarkerFrame& out, std::int64_t& received_ns) {
    stream::Envelope env;
    while (true) {
      if (sub.receive(env, 1000) != stream::ReceiveStatus::Message) return false;
      if (auto* f = std::get_if<proto::MarkerFrame>(&env.message)) {
        received_ns = stream::MonotonicClock::nowNs();
        out = *f;
        return true;
      }
    }
  }
};

// The walk's frames as a Motive server would send them: skeleton "walk" (model 1), markers 1..n.
FrameOfData natnetFrame(const proto::MarkerFrame& m, int number) {
  FrameOfData f;
  f.frame_number = number;
  const int n = m.xyz_size() / 3;
  for (int j = 0; j < n; ++j) {
    LabelledMarker lm;
    lm.id = (1 << 16) | (j + 1);
    lm.position = {m.xyz(3 * j), m.xyz(3 * j + 1), m.xyz(3 * j + 2)};
    lm.size = 0.014f;
    lm.params = m.missing(j) ? MarkerParams::kOccluded : MarkerParams::kPointCloudSolved;
    f.labelled_markers.push_back(lm);
  }
  f.skeletons.push_back({1, {}});
  f.timestamp = m.time_s();
  f.mid_exposure_ticks = 1000;
  f.transmit_ticks = 1000;
  return f;
}

std::vector<std::uint8_t> primer(int which, const std::vector<std::string>& labels) {
  std::vector<std::uint8_t> out;
  const NatNetEncoder encoder(Version(3, 0));
  if (which == 0) {
    ServerInfo info;
    info.sender.setName("bench");
    info.sender.natnet_version = Version(3, 0);
    info.has_connection_info = true;
    info.clock_frequency_hz = 10'000'000;
    info.data_port = 1511;
    info.multicast = 0;
    encoder.encode({static_cast<std::uint16_t>(MessageId::ServerInfo), info}, out);
  } else if (which == 1) {
    ModelDefinitions m;
    m.datasets.push_back(SkeletonDescription{"walk", 1, {}});
    m.datasets.push_back(MarkerSetDescription{"walk", labels});
    encoder.encode({static_cast<std::uint16_t>(MessageId::ModelDef), m}, out);
  } else {
    NatNetEncoder::responseFloat(30.0f, out);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int frames_wanted = argc > 1 ? std::atoi(argv[1]) : 3000;
  const acquisition::Recording rec =
      acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc");
  const acquisition::FileFrameSource file(rec, 30.0);
  const int n = file.framesPerPass();
  std::vector<std::string> framed(n);
  std::vector<std::vector<std::uint8_t>> packets(n);
  proto::MarkerFrame f;
  for (int k = 0; k < n; ++k) {
    file.fill(k, 0, f);
    acquisition::DeviceFrameEncoder::appendFrame(k, f, framed[k]);
  }
  std::string descriptor;
  acquisition::DeviceFrameEncoder::appendDescriptor(file.sessionInfo("usb", false), descriptor);

  zmq::context_t ctx(1);
  // USB path, as bench_usb_latency.
  Path usb_path(ctx, "usb");
  acquisition::DeviceFrameSource usb(usb_path.sink);
  auto feed = [&](const std::string& s) {
    std::int64_t completion = 0;
    for (std::size_t at = 0; at < s.size(); at += 512) {
      completion = stream::MonotonicClock::nowNs();
      usb.consume({reinterpret_cast<const std::uint8_t*>(s.data()) + at, std::min<std::size_t>(512, s.size() - at)},
                  completion);
    }
  };
  feed(descriptor);

  // NatNet path in process: the client primed as a server would (info, definitions, rate).
  Path natnet_path(ctx, "natnet");
  NatNetClient client(natnet_path.sink, [](std::span<const std::uint8_t>) {}, "bench");
  std::int64_t t = stream::MonotonicClock::nowNs();
  for (int k = 0; k < 3; ++k) {
    const auto p = primer(k, file.resampled().labels);
    client.tick(t);
    client.consume({p.data(), p.size()}, t);
  }
  if (!client.hasDescriptor()) {
    std::fprintf(stderr, "NatNet client did not describe the session\n");
    return 1;
  }

  // NatNet path over UDP loopback: a NatNetFrameSource whose "server" is a local socket of ours.
  UdpSocket server;
  server.bind(Ipv4Endpoint::parse("127.0.0.1", 0));
  Path socket_path(ctx, "natnet-udp");
  NatNetSourceOptions so;
  so.server = server.localEndpoint();
  so.local_interface = "127.0.0.1";
  NatNetFrameSource source(so);
  std::vector<std::uint8_t> buf(70000);
  Ipv4Endpoint client_address;
  // Answers the source's commands as Motive would (also later: a stall of the shared machine longer
  // than the client's 0.5 s silence makes it reconnect, and it must find its server again).
  auto serveCommands = [&] {
    bool truncated = false;
    std::ptrdiff_t got;
    while ((got = server.receive({buf.data(), buf.size()}, &client_address, &truncated)) >= 4) {
      const std::uint16_t id = static_cast<std::uint16_t>(buf[0] | buf[1] << 8);
      int which = -1;
      if (id == static_cast<std::uint16_t>(MessageId::Connect)) which = 0;
      else if (id == static_cast<std::uint16_t>(MessageId::RequestModelDef)) which = 1;
      else if (id == static_cast<std::uint16_t>(MessageId::Request)) which = 2;
      if (which < 0) continue;
      const auto p = primer(which, file.resampled().labels);
      server.sendTo({p.data(), p.size()}, client_address);
    }
  };
  for (int i = 0; i < 200 && !source.client().hasDescriptor(); ++i) {
    source.pump(socket_path.sink, 5);
    serveCommands();
  }
  if (!source.client().hasDescriptor()) {
    std::fprintf(stderr, "NatNet source over UDP did not describe the session\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  stream::Envelope env;
  while (socket_path.sub.receive(env, 50) == stream::ReceiveStatus::Message) {
  }
  while (natnet_path.sub.receive(env, 0) == stream::ReceiveStatus::Message) {
  }
  while (usb_path.sub.receive(env, 0) == stream::ReceiveStatus::Message) {
  }

  std::vector<std::int64_t> usb_pub, usb_recv, nn_pub, nn_recv, udp_pub, udp_sent_pub, udp_recv;
  const NatNetEncoder encoder(Version(3, 0));
  for (int k = 0; k < n; ++k) {
    file.fill(k, 0, f);
    encoder.encodeFrame(natnetFrame(f, k + 1), packets[k]);
  }
  proto::MarkerFrame m;
  std::int64_t received = 0;
  int number = n;
  for (int i = 0; i < frames_wanted; ++i) {
    const int k = i % n;
    feed(framed[k]);
    if (!usb_path.receive(m, received)) return std::fprintf(stderr, "usb frame %d not received\n", i), 1;
    if (i >= 100) {
      usb_pub.push_back(m.latency().published_ns() - m.capture_ns());
      usb_recv.push_back(received - m.capture_ns());
    }
    std::this_thread::sleep_for(std::chrono::microseconds(300));

    // In process: a fresh frame number each time, so the client sees no gaps or restarts.
    ++number;
    std::vector<std::uint8_t>& p = packets[k];
    p[4] = static_cast<std::uint8_t>(number), p[5] = static_cast<std::uint8_t>(number >> 8);
    p[6] = static_cast<std::uint8_t>(number >> 16), p[7] = static_cast<std::uint8_t>(number >> 24);
    const std::int64_t arrival = stream::MonotonicClock::nowNs();
    client.consume({p.data(), p.size()}, arrival);
    if (!natnet_path.receive(m, received)) return std::fprintf(stderr, "natnet frame %d not received\n", i), 1;
    if (i >= 100) {
      nn_pub.push_back(m.latency().published_ns() - m.latency().arrived_ns());
      nn_recv.push_back(received - m.latency().arrived_ns());
    }
    std::this_thread::sleep_for(std::chrono::microseconds(300));

    // Over UDP loopback.
    const std::int64_t sent = stream::MonotonicClock::nowNs();
    server.sendTo({p.data(), p.size()}, client_address);
    const std::uint64_t before = source.client().counters().frames;
    for (int tries = 0; source.client().counters().frames == before; ++tries) {
      if (tries == 200) {
        std::fprintf(stderr, "udp frame %d not decoded in 2 s (reconnects %llu, last error '%s')\n", i,
                     (unsigned long long)source.client().counters().reconnects, source.client().lastError().c_str());
        return 1;
      }
      source.pump(socket_path.sink, 10);
      serveCommands();
      if (source.client().counters().frames == before && tries % 10 == 9) server.sendTo({p.data(), p.size()}, client_address);
    }
    if (!socket_path.receive(m, received)) return std::fprintf(stderr, "udp frame %d not received\n", i), 1;
    if (i >= 100) {
      udp_pub.push_back(m.latency().published_ns() - m.latency().arrived_ns());
      udp_sent_pub.push_back(m.latency().published_ns() - sent);
      udp_recv.push_back(received - m.latency().arrived_ns());
    }
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  std::printf("interleaved, %zu frames each (41 markers): USB %zu bytes framed in 512-byte transfers; NatNet 3.0 %zu bytes\n",
              usb_pub.size(), framed[0].size(), packets[0].size());
  report("USB: completion -> published (in-proc)", usb_pub);
  report("NatNet: arrival -> published (in-proc)", nn_pub);
  report("NatNet UDP: arrival -> published", udp_pub);
  report("NatNet UDP: sendto -> published", udp_sent_pub);
  report("USB: completion -> SUB received (tcp)", usb_recv);
  report("NatNet: arrival -> SUB received (tcp)", nn_recv);
  report("NatNet UDP: arrival -> SUB received (tcp)", udp_recv);
  std::printf("ratio p99 NatNet/USB, to published: in-proc %.2f, UDP arrival %.2f\n",
              percentile(nn_pub, 0.99) / percentile(usb_pub, 0.99), percentile(udp_pub, 0.99) / percentile(usb_pub, 0.99));
  std::printf("ratio p99 NatNet/USB, to SUB received: in-proc %.2f, UDP arrival %.2f\n",
              percentile(nn_recv, 0.99) / percentile(usb_recv, 0.99), percentile(udp_recv, 0.99) / percentile(usb_recv, 0.99));
  std::printf("frames: usb %llu, natnet %llu, natnet udp %llu (gaps %llu, errors %llu, reconnects %llu)\n",
              (unsigned long long)usb.counters().frames, (unsigned long long)client.counters().frames,
              (unsigned long long)source.client().counters().frames, (unsigned long long)source.counters().gaps,
              (unsigned long long)source.counters().errors,
              (unsigned long long)source.client().counters().reconnects);
  return 0;
}
