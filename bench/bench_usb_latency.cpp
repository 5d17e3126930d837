// Added latency of the device path: from transfer completion (the timestamp UsbTransferPump takes
// first thing in its callback) to the frame being handed to ZeroMQ (latency.published_ns), and
// on to a SUB socket on TCP loopback receiving it. The real walk is framed as a device sends it;
// each frame arrives as 512-byte transfers, and the timestamp is that of the transfer completing
// the frame, so the figure covers decode + protobuf parse + checks + serialise + send. Frames are
// paced at 1 kHz so each is measured on its own rather than queued behind the previous one.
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
#include "aspace/stream/SessionPublisher.h"
#include "aspace/stream/StatefulPublisher.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/Subscriber.h"

using namespace aspace;

namespace {
double percentile(std::vector<std::int64_t> v, double p) {
  std::sort(v.begin(), v.end());
  return double(v[std::min(v.size() - 1, std::size_t(p * double(v.size())))]) / 1000.0;
}
void report(const char* what, const std::vector<std::int64_t>& ns) {
  std::printf("%-34s n=%zu  median %.1f us  p90 %.1f us  p99 %.1f us  max %.1f us\n", what, ns.size(),
              percentile(ns, 0.5), percentile(ns, 0.9), percentile(ns, 0.99), percentile(ns, 1.0));
}
}  // namespace

int main(int argc, char** argv) {
  const int frames_wanted = argc > 1 ? std::atoi(argv[1]) : 3000;
  const acquisition::Recording rec =
      acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc");
  const acquisition::FileFrameSource file(rec, 30.0);
  std::vector<std::string> framed(file.framesPerPass());
  proto::MarkerFrame f;
  for (int k = 0; k < file.framesPerPass(); ++k) {
    file.fill(k, 0, f);
    acquisition::DeviceFrameEncoder::appendFrame(k, f, framed[k]);
  }
  std::string descriptor;
  acquisition::DeviceFrameEncoder::appendDescriptor(file.sessionInfo("lat", false), descriptor);

  zmq::context_t ctx(1);
  stream::StatefulPublisher bus(ctx, "tcp://127.0.0.1:0", "");
  stream::Publisher& pub = bus.publisher();
  stream::Subscriber sub(ctx);
  sub.connect(pub.endpoint());
  sub.subscribe(stream::Topic::prefix(stream::TopicKind::Frames));
  for (int i = 0; i < 200 && pub.counters().subscriptions == 0; ++i) pub.pollSubscriptions(10);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));

  stream::SessionPublisher sink(bus, "lat", 1);
  acquisition::DeviceFrameSource source(sink);
  auto feed = [&](const std::string& s, std::int64_t& completion) {
    for (std::size_t at = 0; at < s.size(); at += 512) {
      completion = stream::MonotonicClock::nowNs();
      source.consume({reinterpret_cast<const std::uint8_t*>(s.data()) + at, std::min<std::size_t>(512, s.size() - at)},
                     completion);
    }
  };
  std::int64_t completion = 0;
  feed(descriptor, completion);

  std::vector<std::int64_t> to_publish, to_receive;
  stream::Envelope env;
  for (int i = 0; i < frames_wanted; ++i) {
    feed(framed[i % framed.size()], completion);
    if (sub.receive(env, 1000) != stream::ReceiveStatus::Message) {
      std::fprintf(stderr, "frame %d not received\n", i);
      return 1;
    }
    const std::int64_t received = stream::MonotonicClock::nowNs();
    const auto& m = std::get<proto::MarkerFrame>(env.message);
    if (i >= 100) {  // skip warm-up
      to_publish.push_back(m.latency().published_ns() - m.capture_ns());
      to_receive.push_back(received - m.capture_ns());
    }
    std::this_thread::sleep_for(std::chrono::microseconds(1000));
  }
  std::printf("device path latency, %zu frames of %zu bytes (41 markers), 512-byte transfers\n", to_publish.size(),
              framed[0].size());
  report("completion -> published (in-proc)", to_publish);
  report("completion -> SUB received (tcp)", to_receive);
  return 0;
}
