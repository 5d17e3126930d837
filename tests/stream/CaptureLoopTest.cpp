// CaptureLoop in one process over TCP loopback: real recordings as Recorded sources (every frame
// of each session, in order, after its SessionInfo; sequences contiguous; the state endpoint holding
// the last of each), a scripted Live source (device attach and detach in the SessionInfo, the
// source's own capture clock kept, its counters in the heartbeat), and the loop's refusals.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <thread>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/stream/CaptureLoop.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/StateClient.h"
#include "aspace/stream/Subscriber.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::stream;

namespace {

std::unique_ptr<acquisition::FileFrameSource> recording(const std::string& name) {
  return std::make_unique<acquisition::FileFrameSource>(acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + name), 30.0);
}

struct Received {
  std::vector<std::string> order;  // "session:<s>" / "frames:<s>" in arrival order
  std::map<std::string, std::vector<proto::MarkerFrame>> frames;
  std::map<std::string, std::vector<proto::SessionInfo>> infos;
};

Received drain(Subscriber& sub, std::size_t frames_wanted) {
  Received r;
  Envelope env;
  std::size_t frames = 0;
  while (frames < frames_wanted && sub.receive(env, 2000) == ReceiveStatus::Message) {
    if (auto* f = std::get_if<proto::MarkerFrame>(&env.message)) {
      r.order.push_back("frames:" + f->session());
      r.frames[f->session()].push_back(*f);
      ++frames;
    } else if (auto* i = std::get_if<proto::SessionInfo>(&env.message)) {
      r.order.push_back("session:" + i->session());
      r.infos[i->session()].push_back(*i);
    }
  }
  return r;
}

// A device in a script: attaches, describes itself, sends frames stamped with its own clock,
// skips one counter value, detaches, ends.
class ScriptedDevice : public acquisition::FrameSource {
 public:
  Timing timing() const override { return Timing::Live; }
  std::string name() const override { return "scripted 1"; }
  acquisition::SourceCounters counters() const override { return {frames_, 1, 1, 0}; }
  PumpResult pump(acquisition::FrameSink& sink, int) override {
    switch (step_++) {
      case 0: sink.onSourceState(proto::SOURCE_CONNECTED, "connected: scripted"); return PumpResult::Delivered;
      case 1: {
        proto::SessionInfo d;
        d.add_labels("A");
        d.add_labels("B");
        d.set_rate_hz(30.0);
        d.set_source_name("what the device calls itself");
        sink.onDescriptor(d);
        return PumpResult::Delivered;
      }
      case 2: case 3: case 4: case 5: case 6: {
        proto::MarkerFrame f;
        f.set_frame(static_cast<std::uint32_t>(frames_));
        for (int v = 0; v < 6; ++v) f.add_xyz(0.1f * v);
        f.set_capture_ns(1000 + 10 * static_cast<std::int64_t>(frames_));
        ++frames_;
        sink.onFrame(f);
        return PumpResult::Delivered;
      }
      case 7: sink.onSourceState(proto::SOURCE_DISCONNECTED, "device gone: unplugged"); return PumpResult::Delivered;
      default: return PumpResult::Ended;
    }
  }

 private:
  int step_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace

TEST(CaptureLoop, RecordingsArriveWholeInOrderAfterTheirSessionInfo) {
  ShutdownSignal::reset();
  zmq::context_t ctx(1);
  StatefulPublisher bus(ctx, "tcp://127.0.0.1:0", "tcp://127.0.0.1:0");
  Subscriber sub(ctx);
  sub.connect(bus.publisher().endpoint());
  sub.subscribe("");
  CaptureLoopOptions o;
  o.max = true;
  o.wait_subscriber_s = 5;
  CaptureLoop loop(bus, o);
  auto walk = recording("/trc/opensim/subject01_walk1.trc");  // 76 frames at 30 Hz
  auto gait = recording("/trc/btk/Gait.trc");                 // 146
  const auto walk_copy = recording("/trc/opensim/subject01_walk1.trc");
  loop.add(std::move(walk), "walk", 42);
  loop.add(std::move(gait), "gait", 42);
  const CaptureCounters c = loop.run();
  EXPECT_FALSE(c.interrupted);
  EXPECT_EQ(c.frames, 76u + 146u);
  EXPECT_EQ(c.ticks, 146u);  // one frame per source per tick; the loop ends with the last frame

  const Received r = drain(sub, 76 + 146);
  for (const std::string s : {"walk", "gait"}) {
    const auto first_frame = std::find(r.order.begin(), r.order.end(), "frames:" + s);
    const auto first_info = std::find(r.order.begin(), r.order.end(), "session:" + s);
    EXPECT_LT(first_info, first_frame) << s;
    ASSERT_FALSE(r.infos.at(s).empty());
    EXPECT_EQ(r.infos.at(s)[0].source(), proto::SOURCE_FILE);
    EXPECT_EQ(r.infos.at(s)[0].epoch(), 42u);
  }
  ASSERT_EQ(r.frames.at("walk").size(), 76u);
  ASSERT_EQ(r.frames.at("gait").size(), 146u);
  proto::MarkerFrame expected;
  for (std::size_t k = 0; k < 76; ++k) {
    const auto& f = r.frames.at("walk")[k];
    EXPECT_EQ(f.sequence(), k);
    EXPECT_EQ(f.epoch(), 42u);
    walk_copy->fill(static_cast<int>(k), 0, expected);
    ASSERT_EQ(f.xyz_size(), expected.xyz_size());
    EXPECT_EQ(f.xyz(60), expected.xyz(60));
    EXPECT_GT(f.capture_ns(), 0);  // the release time
    EXPECT_GE(f.latency().published_ns(), f.latency().capture_ns());
  }
  // The state endpoint holds the last frame and the SessionInfo of each session.
  std::atomic<bool> stop{false};
  std::thread serving([&] {
    while (!stop) bus.serve(20);
  });
  StateClient client(ctx);
  std::vector<Envelope> snapshot;
  EXPECT_EQ(client.fetch(bus.stateServer()->endpoint(), "gait", 2000, snapshot), SnapshotStatus::Ok);
  stop = true;
  serving.join();
  ASSERT_EQ(snapshot.size(), 2u);
  for (const Envelope& e : snapshot)
    if (auto* f = std::get_if<proto::MarkerFrame>(&e.message)) EXPECT_EQ(f->frame(), 145u);
}

TEST(CaptureLoop, ALiveSourceKeepsItsClockAndItsStateAndCountsReachTheSessionInfo) {
  ShutdownSignal::reset();
  zmq::context_t ctx(1);
  StatefulPublisher bus(ctx, "tcp://127.0.0.1:0", "");
  Subscriber sub(ctx);
  sub.connect(bus.publisher().endpoint());
  sub.subscribe("");
  for (int i = 0; i < 100 && bus.publisher().counters().subscriptions == 0; ++i) bus.publisher().pollSubscriptions(20);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CaptureLoop loop(bus, CaptureLoopOptions{});
  loop.add(std::make_unique<ScriptedDevice>(), "dev", 7);
  const CaptureCounters c = loop.run();
  EXPECT_EQ(c.frames, 5u);
  EXPECT_EQ(c.ticks, 0u);
  const Received r = drain(sub, 5);
  ASSERT_EQ(r.frames.at("dev").size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(r.frames.at("dev")[k].capture_ns(), 1000 + 10 * static_cast<std::int64_t>(k));  // the device's clock
    EXPECT_EQ(r.frames.at("dev")[k].sequence(), k);
  }
  Envelope env;
  std::vector<proto::SessionInfo> infos = r.infos.count("dev") ? r.infos.at("dev") : std::vector<proto::SessionInfo>{};
  while (sub.receive(env, 300) == ReceiveStatus::Message)
    if (auto* i = std::get_if<proto::SessionInfo>(&env.message)) infos.push_back(*i);
  ASSERT_GE(infos.size(), 4u);  // connected, descriptor, disconnected, stopped (+ heartbeats)
  EXPECT_EQ(infos.front().source_state(), proto::SOURCE_CONNECTED);
  EXPECT_EQ(infos.front().source(), proto::SOURCE_DEVICE);
  EXPECT_EQ(infos.front().source_name(), "scripted 1");  // what was opened, before any descriptor
  bool described = false, gone = false;
  for (const auto& i : infos) {
    described = described || i.labels_size() == 2;
    gone = gone || i.source_detail() == "device gone: unplugged";
    EXPECT_EQ(i.source_name(), "scripted 1");
  }
  EXPECT_TRUE(described);
  EXPECT_TRUE(gone);
  EXPECT_EQ(infos.back().source_state(), proto::SOURCE_DISCONNECTED);
  EXPECT_EQ(infos.back().source_detail(), "capture stopped");
  EXPECT_EQ(infos.back().labels_size(), 2);
}

TEST(CaptureLoop, RefusesARepeatedSessionAndMixedTimings) {
  zmq::context_t ctx(1);
  StatefulPublisher bus(ctx, "tcp://127.0.0.1:0", "");
  CaptureLoop loop(bus, CaptureLoopOptions{});
  loop.add(recording("/trc/opensim/subject01_walk1.trc"), "walk", 1);
  try {
    loop.add(recording("/trc/btk/Gait.trc"), "walk", 1);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("session 'walk' given twice"), std::string::npos) << e.what();
  }
  try {
    loop.add(std::make_unique<ScriptedDevice>(), "dev", 1);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot share one run"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loop.add(recording("/trc/btk/Gait.trc"), "bad name/", 1), std::invalid_argument);
  EXPECT_EQ(loop.size(), 1u);
}
}  // namespace ASPACE_TEST_FILE
