// No silent loss (docs/hardening.md): messages are dropped on purpose at each hop of the pipeline —
// capture -> online, online -> subscriber, bus -> record, record -> replay/export — by a relay that
// drops chosen sequence numbers (or by zeroing records in a session file), and the counters the
// next stage reports must equal exactly what was dropped. All processes are the real binaries over
// TCP loopback; the frames are real recordings.
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <zmq.hpp>

#include "Campaign.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/replay/SessionFile.h"
#include "aspace/replay/SessionWriter.h"
#include "aspace/stream/Topic.h"
#include "aspace/stream/WireCodec.h"
#include "stream/OnlineFixture.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using nlohmann::json;
using namespace aspace;
using namespace aspace::harden;

namespace {

const std::string kBinary = ASPACE_BINARY;
std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }


std::uint64_t sequenceOf(const stream::WireMessage& m) {
  return std::visit(
      [](const auto& x) -> std::uint64_t {
        if constexpr (requires { x.sequence(); }) return x.sequence();
        else return ~0ull;
      },
      m);
}

/// SUB -> XPUB relay on its own thread, dropping the messages `drop` picks (the injected loss).
class LossyRelay {
 public:
  LossyRelay(std::string downstream, std::function<bool(const stream::Envelope&)> drop)
      : downstream_(std::move(downstream)), drop_(std::move(drop)) {
    thread_ = std::thread([this] { loop(); });
    while (!bound_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~LossyRelay() {
    stop_ = true;
    thread_.join();
  }
  void connectUpstream(const std::string& upstream) {
    std::lock_guard<std::mutex> lock(mutex_);
    upstream_ = upstream;
  }
  /// Waits until something downstream subscribed.
  bool waitForSubscriber(int timeout_ms) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (subscriptions_ == 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return subscriptions_ > 0;
  }
  int dropped() const { return dropped_; }
  int forwarded() const { return forwarded_; }

 private:
  void loop() {
    zmq::context_t context(1);
    zmq::socket_t out(context, zmq::socket_type::xpub), in(context, zmq::socket_type::sub);
    out.set(zmq::sockopt::sndhwm, 100000);
    out.set(zmq::sockopt::xpub_verbose, 1);
    in.set(zmq::sockopt::rcvhwm, 100000);
    in.set(zmq::sockopt::subscribe, "");
    out.bind(downstream_);
    bound_ = true;
    bool connected = false;
    stream::WireCodec codec;
    stream::Envelope env;
    while (!stop_) {
      if (!connected) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!upstream_.empty()) {
          in.connect(upstream_);
          connected = true;
        }
      }
      zmq::pollitem_t items[2] = {{in.handle(), 0, ZMQ_POLLIN, 0}, {out.handle(), 0, ZMQ_POLLIN, 0}};
      zmq::poll(items, 2, std::chrono::milliseconds(20));
      zmq::message_t notice;
      while (out.recv(notice, zmq::recv_flags::dontwait))
        if (notice.size() > 0 && static_cast<const char*>(notice.data())[0] == 1) ++subscriptions_;
      zmq::message_t topic, payload;
      while (in.recv(topic, zmq::recv_flags::dontwait)) {
        if (!topic.more()) continue;
        (void)in.recv(payload, zmq::recv_flags::none);
        if (codec.decode(topic.to_string_view(), payload.to_string_view(), env) == stream::DecodeStatus::Ok && drop_(env)) {
          ++dropped_;
          continue;
        }
        out.send(topic, zmq::send_flags::sndmore);
        out.send(payload, zmq::send_flags::none);
        ++forwarded_;
      }
    }
  }
  std::string downstream_, upstream_;
  std::function<bool(const stream::Envelope&)> drop_;
  std::mutex mutex_;
  std::atomic<bool> bound_{false}, stop_{false};
  std::atomic<int> subscriptions_{0}, dropped_{0}, forwarded_{0};
  std::thread thread_;
};

/// Frames of `recording` at 30 Hz: how many a capture of it publishes.
int framesOf(const std::string& recording) {
  return acquisition::FileFrameSource(acquisition::readRecording(recording), 30.0).framesPerPass();
}

/// Sequence numbers to drop: three runs (2, 1 and 5 long) well inside [0, n).
std::set<std::uint64_t> dropSet(int n) {
  const std::uint64_t q = static_cast<std::uint64_t>(n) / 4;
  return {q, q + 1, 2 * q, 3 * q, 3 * q + 1, 3 * q + 2, 3 * q + 3, 3 * q + 4};
}
constexpr int kDropRuns = 3;

json sessionsInfo(const std::string& file) {
  const CommandRun r = run({"sessions", "info", "--json", file});
  EXPECT_EQ(r.status, 0) << r.err;
  return json::parse(r.out);
}

}  // namespace

TEST(LossInjection, CaptureToOnline) {
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  const std::string walk = aspace::test::kCmu + "35_02.amc";
  const auto drop = dropSet(framesOf(walk));
  const int relay = freePortPair(), cap = freePortPair(), onl = freePortPair();
  LossyRelay lossy(ep(relay), [&](const stream::Envelope& e) {
    return e.topic.kind == stream::TopicKind::Frames && drop.count(sequenceOf(e.message));
  });
  ChildProcess online("online", {kBinary, "online", "--model", model, "--frames", ep(relay), "--frames-state",
                                 ep(cap + 1), "--publish", ep(onl)});
  ASSERT_TRUE(online.waitForErr("publishing on", 15000)) << online.err();
  ASSERT_TRUE(lossy.waitForSubscriber(5000));
  zmq::context_t context(1);
  stream::Subscriber phases(context);
  phases.subscribe("phase/");
  phases.connect(ep(onl));
  lossy.connectUpstream(ep(cap));
  ChildProcess capture("capture", {kBinary, "capture", walk, "--publish", ep(cap), "--speed", "4", "--wait-subscriber",
                                   "10", "--quiet"});
  std::uint64_t last_lost = 0;
  stream::Envelope env;
  for (int quiet_ms = 0; quiet_ms < 600;) {  // until the capture has ended and the stage fallen silent
    if (phases.receive(env, 50) == stream::ReceiveStatus::Message) {
      last_lost = std::get<proto::PhaseState>(env.message).frames_lost();
      quiet_ms = 0;
    } else if (capture.wait(0)) {
      quiet_ms += 50;
    }
  }
  EXPECT_EQ(capture.wait(1000), 0) << capture.err();
  online.signal(SIGTERM);
  ASSERT_EQ(online.wait(3000), 0) << online.err();
  const json stats = lastJson(online.err(), "online-stats");
  EXPECT_EQ(lossy.dropped(), static_cast<int>(drop.size()));
  EXPECT_EQ(stats["frames_lost"], drop.size()) << stats.dump();
  EXPECT_EQ(stats["gaps"], kDropRuns) << stats.dump();
  EXPECT_EQ(last_lost, drop.size()) << "the PhaseState says it too";
}

TEST(LossInjection, OnlineToSubscriber) {
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  const std::string walk = aspace::test::kCmu + "35_02.amc";
  const auto drop = dropSet(framesOf(walk));
  const int relay = freePortPair(), cap = freePortPair(), onl = freePortPair();
  LossyRelay lossy(ep(relay), [&](const stream::Envelope& e) {
    return e.topic.kind == stream::TopicKind::Phase && drop.count(sequenceOf(e.message));
  });
  ChildProcess listen("listen", {kBinary, "listen", ep(relay), "--json", "--no-state", "--timeout", "30"});
  ASSERT_TRUE(lossy.waitForSubscriber(5000));
  ChildProcess online("online", {kBinary, "online", "--model", model, "--frames", ep(cap), "--publish", ep(onl)});
  ASSERT_TRUE(online.waitForErr("publishing on", 15000)) << online.err();
  lossy.connectUpstream(ep(onl));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the relay's subscription reaches the stage
  ChildProcess capture("capture", {kBinary, "capture", walk, "--publish", ep(cap), "--speed", "4", "--wait-subscriber",
                                   "10", "--quiet"});
  EXPECT_EQ(capture.wait(20000), 0) << capture.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  listen.signal(SIGINT);
  ASSERT_EQ(listen.wait(3000), 0) << listen.err();
  online.signal(SIGTERM);
  ASSERT_EQ(online.wait(3000), 0);
  const json stats = lastJson(listen.err(), "stats");
  EXPECT_EQ(lossy.dropped(), static_cast<int>(drop.size()));
  EXPECT_EQ(stats["lost"], drop.size()) << stats.dump();
  EXPECT_EQ(stats["gaps"], kDropRuns) << stats.dump();
}

TEST(LossInjection, BusToRecord) {
  Scratch dir("loss_record");
  const std::string walk = data("trc/opensim/subject01_walk1.trc");
  const int n = framesOf(walk);
  const auto drop = dropSet(n);
  const int relay = freePortPair(), cap = freePortPair();
  LossyRelay lossy(ep(relay), [&](const stream::Envelope& e) {
    return e.topic.kind == stream::TopicKind::Frames && drop.count(sequenceOf(e.message));
  });
  const std::string file = dir.file("lossy.asr");
  ChildProcess record("record", {kBinary, "record", "--from", ep(relay), "--out", file, "--quiet"});
  ASSERT_TRUE(lossy.waitForSubscriber(5000));
  lossy.connectUpstream(ep(cap));
  ChildProcess capture("capture", {kBinary, "capture", walk, "--publish", ep(cap), "--max", "--wait-subscriber", "10",
                                   "--quiet"});
  EXPECT_EQ(capture.wait(20000), 0) << capture.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  record.signal(SIGINT);
  ASSERT_EQ(record.wait(3000), 0) << record.err();
  const json info = sessionsInfo(file);
  ASSERT_EQ(info["sessions"].size(), 1u);
  const json& s = info["sessions"][0];
  EXPECT_EQ(lossy.dropped(), static_cast<int>(drop.size()));
  EXPECT_EQ(s["frames"], n - static_cast<int>(drop.size())) << s.dump();
  EXPECT_EQ(s["frames_lost"], drop.size()) << s.dump();
  EXPECT_EQ(s["gaps"], kDropRuns) << s.dump();
}

TEST(LossInjection, RecordToReplayAndExport) {
  Scratch dir("loss_replay");
  const std::string walk = data("trc/opensim/subject01_walk1.trc");
  const int n = framesOf(walk);
  // A clean recording of a real capture.
  const int cap = freePortPair();
  const std::string file = dir.file("clean.asr");
  ChildProcess record("record", {kBinary, "record", "--from", ep(cap), "--out", file, "--quiet"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ChildProcess capture("capture", {kBinary, "capture", walk, "--publish", ep(cap), "--max", "--wait-subscriber", "10",
                                   "--quiet"});
  EXPECT_EQ(capture.wait(20000), 0) << capture.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  record.signal(SIGINT);
  ASSERT_EQ(record.wait(3000), 0);
  ASSERT_EQ(sessionsInfo(file)["frames"], n);
  // Zero the records of the frames in two runs (a disk error, say): [a, a+5) and b.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> frames;  // sequence -> record offset
  std::uint64_t data_end = 0;
  {
    replay::SessionFile f(file);
    data_end = f.dataEnd();
    stream::WireCodec codec;
    stream::Envelope env;
    f.forEach([&](const replay::RecordView& r) {
      std::string_view topic, payload;
      if (r.type == replay::RecordType::Message && replay::SessionFile::splitMessage(r.body, topic, payload) &&
          codec.decode(topic, payload, env) == stream::DecodeStatus::Ok && env.topic.kind == stream::TopicKind::Frames)
        frames.emplace_back(sequenceOf(env.message), r.offset);
      return true;
    });
  }
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(n));
  std::string bytes = readBytes(file);
  const std::size_t a = static_cast<std::size_t>(n) / 3, b = 2 * static_cast<std::size_t>(n) / 3;
  auto zero = [&](std::size_t first, std::size_t last) {  // the records of frames[first..last]
    const std::uint64_t from = frames[first].second;
    const std::uint64_t to = last + 1 < frames.size() ? frames[last + 1].second : data_end;
    std::fill(bytes.begin() + static_cast<std::ptrdiff_t>(from), bytes.begin() + static_cast<std::ptrdiff_t>(to), '\0');
  };
  zero(a, a + 4);
  zero(b, b);
  const std::size_t lost = 6;
  writeBytes(file, bytes);
  // --verify finds both stretches.
  const CommandRun verify = run({"sessions", "info", "--verify", file});
  EXPECT_EQ(verify.status, 1);
  EXPECT_NE(verify.err.find("error: " + file + ": 2 corrupt record(s)"), std::string::npos) << verify.err;
  // Replayed into a fresh recorder: the frames lost show as exactly that many lost, in two gaps.
  const int rep = freePortPair();
  const std::string again = dir.file("again.asr");
  ChildProcess record2("record", {kBinary, "record", "--from", ep(rep), "--out", again, "--quiet"});
  const CommandRun replayed = run({"replay", file, "--publish", ep(rep), "--max", "--state", "-"}, 20.0);  // waits for record2
  EXPECT_EQ(replayed.status, 0) << replayed.err;
  EXPECT_NE(replayed.err.find("2 corrupt record(s) skipped"), std::string::npos) << replayed.err;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  record2.signal(SIGINT);
  ASSERT_EQ(record2.wait(3000), 0);
  const json s = sessionsInfo(again)["sessions"][0];
  EXPECT_EQ(s["frames"], n - static_cast<int>(lost)) << s.dump();
  EXPECT_EQ(s["frames_lost"], lost) << s.dump();
  EXPECT_EQ(s["gaps"], 2) << s.dump();
  // Exported: CSV holds the readable frames; C3D says how many rows have none.
  const CommandRun csv = run({"export", file, "--csv", dir.file("csv")});
  EXPECT_EQ(csv.status, 0) << csv.err;
  EXPECT_NE(csv.err.find("2 corrupt record(s) skipped"), std::string::npos) << csv.err;
  const auto markers = sessionsInfo(file)["sessions"][0]["markers"].get<std::size_t>();
  const std::string rows = readBytes(dir.file("csv/frames.csv"));
  EXPECT_EQ(static_cast<std::size_t>(std::count(rows.begin(), rows.end(), '\n')), 1 + (n - lost) * markers);
  const CommandRun c3d = run({"export", file, "--c3d", dir.file("out.c3d")});
  EXPECT_EQ(c3d.status, 0) << c3d.err;
  EXPECT_NE(c3d.err.find(std::to_string(lost) + " of " + std::to_string(n) + " rows have no recorded frame"),
            std::string::npos)
      << c3d.err;
}

TEST(LossInjection, ReplayAtFullSpeedWaitsForItsSubscriber) {
  // Before: `replay --max` published everything before anyone joined; with --wait-subscriber a
  // listener saw 1248 of 1502 frames (256 dropped as stale against the state snapshot).
  Scratch dir("loss_wait");
  const std::string file = dir.file("long.asr");
  {
    replay::SessionWriter w(file, replay::WriterOptions{true, false});
    acquisition::FileFrameSource walk(acquisition::TrcReader::read(data("trc/opensim/subject01_walk1.trc")));
    stream::WireCodec codec;
    stream::Envelope env;
    auto put = [&](auto& m, std::int64_t t) {
      stream::WireCodec::stamp(m);
      const std::string topic = stream::Topic::build(stream::WireCodec::kindOf(m), m.session());
      const std::string payload = m.SerializeAsString();
      ASSERT_EQ(codec.decode(topic, payload, env), stream::DecodeStatus::Ok);
      w.appendMessage(t, topic, payload, env);
    };
    auto info = walk.sessionInfo("walk", true);
    info.set_epoch(5);
    put(info, 1'000'000'000);
    for (int k = 0; k < 1502; ++k) {
      proto::MarkerFrame f;
      walk.fill(k % walk.framesPerPass(), static_cast<std::uint32_t>(k / walk.framesPerPass()), f);
      f.set_session("walk");
      f.set_epoch(5);
      f.set_sequence(static_cast<std::uint64_t>(k));
      put(f, 1'000'000'000 + k * 33'333'333ll);
    }
    w.close();
  }
  const int port = freePortPair();
  ChildProcess replay_p("replay", {kBinary, "replay", file, "--publish", ep(port), "--max"});
  ASSERT_TRUE(replay_p.waitForErr("waiting up to 10 s for a subscriber", 5000)) << replay_p.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // nobody there yet: nothing may go
  ChildProcess listen("listen", {kBinary, "listen", ep(port), "--json", "--timeout", "10"});
  EXPECT_EQ(replay_p.wait(10000), 0) << replay_p.err();  // replay lingers until its queue is sent
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  listen.signal(SIGINT);
  EXPECT_EQ(listen.wait(3000), 0);
  int frames = 0;
  std::istringstream out(listen.out());
  for (std::string line; std::getline(out, line);)
    if (line.find("\"type\":\"frame\"") != std::string::npos) ++frames;
  EXPECT_EQ(frames, 1502) << listen.err();
  EXPECT_EQ(lastJson(listen.err(), "stats")["stale"], 0) << listen.err();
}
}  // namespace ASPACE_TEST_FILE
