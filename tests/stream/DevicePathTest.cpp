// The device path end to end over a real loopback socket: the real walk
// (data/trc/opensim/subject01_walk1.trc) framed as a device sends it, cut into transfer-sized
// chunks with garbage and a corrupted frame, through DeviceFrameSource -> SessionPublisher ->
// StatefulPublisher -> Subscriber. This is the code a USB device's completed transfers run through
// (UsbTransferPump only calls DeviceFrameSource::consume). And the real-device test, which needs
// a virtual USB host and gadget from the kernel, says why it is skipped when there is none.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <zmq.hpp>

#include "aspace/acquisition/DeviceFrameEncoder.h"
#include "aspace/acquisition/DeviceFrameSource.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/SessionPublisher.h"
#include "aspace/stream/StatefulPublisher.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/Subscriber.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using ::testing::HasSubstr;

namespace {

std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

struct Loopback {
  zmq::context_t ctx{1};
  stream::StatefulPublisher bus{ctx, "tcp://127.0.0.1:0", "tcp://127.0.0.1:0"};
  stream::Publisher& pub = bus.publisher();
  stream::Subscriber sub{ctx};
  Loopback() {
    sub.connect(pub.endpoint());
    sub.subscribe("");
    // Wait for the subscription to arrive so nothing is lost to the slow joiner.
    for (int i = 0; i < 100 && pub.counters().subscriptions == 0; ++i) pub.pollSubscriptions(20);
  }
};

}  // namespace

TEST(DevicePath, RealWalkFromChunksToSubscriber) {
  const acquisition::Recording rec =
      acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc");
  const acquisition::FileFrameSource file(rec, 30.0);
  std::string stream;
  acquisition::DeviceFrameEncoder::appendDescriptor(file.sessionInfo("device-walk", false), stream);
  std::vector<proto::MarkerFrame> sent(file.framesPerPass());
  std::size_t corrupted_size = 0;
  for (int k = 0; k < file.framesPerPass(); ++k) {
    file.fill(k, 0, sent[k]);
    if (k % 10 == 5) stream += "\x41\x53\x50garbage";  // line noise between frames
    std::string framed;
    acquisition::DeviceFrameEncoder::appendFrame(k, sent[k], framed);
    if (k == 30) {
      framed[20] ^= 0x10;  // corrupted in transit: dropped, counted as a device gap
      corrupted_size = framed.size();
    }
    stream += framed;
  }
  Loopback net;
  ASSERT_GT(net.pub.counters().subscriptions, 0u);
  stream::SessionPublisher sink(net.bus, "dev1", 77);
  acquisition::DeviceFrameSource source(sink);
  sink.onSourceState(proto::SOURCE_CONNECTED, "connected");
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::size_t> chunk(1, 512);  // full-speed bulk packets are 64, high-speed 512
  for (std::size_t at = 0; at < stream.size();) {
    const std::size_t n = std::min(chunk(rng), stream.size() - at);
    source.consume(bytes(stream).subspan(at, n), stream::MonotonicClock::nowNs());
    at += n;
  }
  sink.setSourceCounters(source.sourceCounters());
  sink.onSourceState(proto::SOURCE_DISCONNECTED, "device gone: device unplugged; waiting for it to return");

  std::vector<proto::SessionInfo> infos;
  std::vector<proto::MarkerFrame> frames;
  stream::SequenceTracker seq;
  stream::Envelope env;
  while (net.sub.receive(env, 500) == stream::ReceiveStatus::Message) {
    if (auto* f = std::get_if<proto::MarkerFrame>(&env.message)) {
      seq.observe(f->session(), f->epoch(), f->sequence());
      frames.push_back(*f);
    } else if (auto* i = std::get_if<proto::SessionInfo>(&env.message)) {
      infos.push_back(*i);
    }
    if (infos.size() == 3) break;
  }
  ASSERT_EQ(infos.size(), 3u);  // connected, descriptor, disconnected
  EXPECT_EQ(infos[0].source_state(), proto::SOURCE_CONNECTED);
  EXPECT_EQ(infos[1].labels_size(), 41);
  EXPECT_EQ(infos[1].rate_hz(), 30.0);
  EXPECT_EQ(infos[1].source(), proto::SOURCE_DEVICE);
  EXPECT_EQ(infos[1].source_name(), rec.file);  // the descriptor's; UsbFrameSource names itself instead
  EXPECT_EQ(infos[1].session(), "dev1");
  EXPECT_EQ(infos[2].source_state(), proto::SOURCE_DISCONNECTED);
  EXPECT_THAT(infos[2].source_detail(), HasSubstr("unplugged"));
  EXPECT_EQ(infos[2].source_gaps(), 1u);
  EXPECT_EQ(infos[2].source_frames_lost(), 1u);
  EXPECT_EQ(infos[2].source_errors(), 1u);  // the bad payload CRC; "ASPgarbage" is only skipped bytes
  // 8 x "ASPgarbage" (k = 5, 15, ..., 75) and the whole corrupted frame.
  EXPECT_EQ(source.decoder().counters().skipped_bytes, 8u * 10u + corrupted_size);
  // 75 of 76 frames, in order, no bus-level gaps (the device gap is reported in SessionInfo).
  ASSERT_EQ(frames.size(), 75u);
  EXPECT_EQ(seq.stats("dev1")->gaps, 0u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const int k = static_cast<int>(i < 30 ? i : i + 1);
    EXPECT_EQ(frames[i].sequence(), i);
    EXPECT_EQ(frames[i].epoch(), 77u);
    EXPECT_EQ(frames[i].source_frame(), k);
    EXPECT_EQ(frames[i].time_s(), sent[k].time_s());
    ASSERT_EQ(frames[i].xyz_size(), 123);
    EXPECT_EQ(frames[i].xyz(60), sent[k].xyz(60));
    EXPECT_GE(frames[i].latency().published_ns(), frames[i].latency().capture_ns());
    EXPECT_GT(frames[i].capture_ns(), 0);
  }
  // The state endpoint's cache holds the last frame and the last SessionInfo, as sent.
  std::vector<std::pair<std::string, std::string>> snap;
  net.bus.cache().snapshot("dev1", snap);
  ASSERT_EQ(snap.size(), 2u);
  proto::MarkerFrame last;
  for (const auto& [topic, payload] : snap)
    if (topic == "frames/dev1") {
      ASSERT_TRUE(last.ParseFromString(payload));
    }
  EXPECT_EQ(last.source_frame(), 75);
}

TEST(DevicePath, EndToEndThroughARealUsbDevice) {
  // A real device needs a USB host controller with a device on it: on a machine without USB
  // hardware, the kernel's virtual host + gadget (dummy_hcd with configfs/FunctionFS) or USB/IP.
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<std::string> missing;
  if (!fs::exists("/sys/bus/usb", ec)) missing.push_back("no USB bus (/sys/bus/usb absent: no host controller, no dummy_hcd)");
  if (!fs::exists("/sys/kernel/config/usb_gadget", ec))
    missing.push_back("no configfs USB gadget support (/sys/kernel/config/usb_gadget absent)");
  if (!fs::exists("/sys/class/udc", ec) || fs::is_empty("/sys/class/udc", ec))
    missing.push_back("no USB device controller (/sys/class/udc empty: dummy_hcd not loaded)");
  bool functionfs = false;
  {
    std::ifstream fsl("/proc/filesystems");
    std::string line;
    while (std::getline(fsl, line)) functionfs = functionfs || line.find("functionfs") != std::string::npos;
  }
  if (!functionfs) missing.push_back("no functionfs in /proc/filesystems");
  if (!fs::exists("/sys/bus/usb/drivers/usbip-host", ec)) missing.push_back("no USB/IP host driver");
  std::string why;
  for (const auto& m : missing) why += "\n  - " + m;
  if (!missing.empty())
    GTEST_SKIP() << "no real or virtual USB device can exist on this machine:" << why
                 << "\n  (the device path is covered above by DevicePath.RealWalkFromChunksToSubscriber, which "
                    "runs the same DeviceFrameSource/SessionPublisher code a device's transfers run through)";
  GTEST_SKIP() << "a virtual USB host and gadget are available, but the FunctionFS test gadget is not written yet "
                  "(see docs/usb-device-protocol.md, 'Testing with a real device')";
}
}  // namespace ASPACE_TEST_FILE
