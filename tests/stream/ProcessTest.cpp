// The real `aspace capture` and `aspace listen` processes over real TCP loopback sockets, on real
// recordings: every frame in order, several sessions, late join through the state endpoint,
// garbage and wrong-schema messages, publisher restarts, and clean stops on SIGTERM.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "ChildProcess.h"
#include "StatsLine.h"
#include "aspace/stream/WireCodec.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using aspace::test::lines;
using nlohmann::json;

namespace {
const std::string kBinary = ASPACE_BINARY;
const std::string kWalk1 = std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc";   // 76 frames at 30 Hz
const std::string kWalk2 = std::string(ASPACE_DATA_DIR) + "/trc/opensim/motion_capture_walk.trc";  // 72 frames

std::vector<json> jsonLines(const std::string& text) {
  std::vector<json> out;
  for (const auto& line : lines(text)) out.push_back(json::parse(line));
  return out;
}
json lastStats(const ChildProcess& listener) { return aspace::test::lastStatsLine(listener); }
}  // namespace

TEST(CaptureListen, EveryFrameOfARecordingInOrderAtMaxSpeed) {
  const int port = freePortPair();
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  ChildProcess listen("listen", {kBinary, "listen", ep, "--json", "--no-state", "--count", "77", "--timeout", "20"});
  ChildProcess capture("capture", {kBinary, "capture", kWalk1, "--publish", ep, "--max", "--wait-subscriber", "10"});
  ASSERT_EQ(capture.wait(20000), 0) << capture.err();
  ASSERT_EQ(listen.wait(20000), 0) << listen.err();
  const auto got = jsonLines(listen.out());
  ASSERT_EQ(got.size(), 77u);
  EXPECT_EQ(got[0]["type"], "session");
  EXPECT_EQ(got[0]["session"], "subject01_walk1");
  EXPECT_EQ(got[0]["labels"].size(), 41u);
  EXPECT_EQ(got[0]["frame_count"], 76);
  for (int k = 0; k < 76; ++k) {
    const json& f = got[1 + k];
    ASSERT_EQ(f["type"], "frame");
    EXPECT_EQ(f["sequence"], k);
    EXPECT_EQ(f["frame"], k);
    EXPECT_EQ(f["missing"], 0);
    EXPECT_FALSE(f.contains("lost_before"));
  }
  EXPECT_EQ(got[76]["source_frame"], 151);
  EXPECT_DOUBLE_EQ(got[76]["time_s"].get<double>(), 2.5);
  const json stats = lastStats(listen);
  EXPECT_EQ(stats["decoded"], 77);
  EXPECT_EQ(stats["gaps"], 0);
  EXPECT_EQ(stats["lost"], 0);
  EXPECT_EQ(stats["garbage"], 0);
  EXPECT_NE(capture.err().find("finished, 76 frames in 76 ticks, send failures 0"), std::string::npos) << capture.err();
}

TEST(CaptureListen, SeveralSessionsFromOneProcess) {
  const int port = freePortPair();
  const std::string ep = std::to_string(port);  // bare port = loopback
  ChildProcess listen("listen", {kBinary, "listen", ep, "--json", "--no-state", "--count", "150", "--timeout", "20"});
  ChildProcess capture("capture", {kBinary, "capture", kWalk1, kWalk2, "--session", "left", "--session", "right",
                                   "--publish", ep, "--max", "--wait-subscriber", "10"});
  ASSERT_EQ(capture.wait(20000), 0) << capture.err();
  ASSERT_EQ(listen.wait(20000), 0) << listen.err();
  std::map<std::string, int> frames, infos;
  std::map<std::string, int> next;
  for (const auto& j : jsonLines(listen.out())) {
    if (j["type"] == "session") ++infos[j["session"]];
    if (j["type"] != "frame") continue;
    const std::string s = j["session"];
    EXPECT_EQ(j["sequence"], next[s]++) << s;
    ++frames[s];
  }
  EXPECT_EQ(infos["left"], 1);
  EXPECT_EQ(infos["right"], 1);
  EXPECT_EQ(frames["left"], 76);
  EXPECT_EQ(frames["right"], 72);
}

TEST(CaptureListen, LateJoinerGetsSessionInfoAtOnceFromTheStateEndpoint) {
  const int port = freePortPair();
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  // SessionInfo only every 60 s on the PUB socket: only the snapshot can deliver it quickly.
  ChildProcess capture("capture", {kBinary, "capture", kWalk1, "--publish", ep, "--loop", "--info-interval", "60"});
  ASSERT_TRUE(capture.waitForErr("state on tcp://127.0.0.1:" + std::to_string(port + 1), 5000)) << capture.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // join well after the start
  const auto t0 = std::chrono::steady_clock::now();
  ChildProcess listen("listen", {kBinary, "listen", ep, "--json", "--count", "3", "--timeout", "10"});
  ASSERT_EQ(listen.wait(10000), 0) << listen.err();
  const double elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const auto got = jsonLines(listen.out());
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0]["type"], "session");
  EXPECT_EQ(got[0]["snapshot"], true);
  EXPECT_EQ(got[0]["labels"].size(), 41u);
  EXPECT_EQ(got[0]["looping"], true);
  EXPECT_EQ(got[1]["type"], "frame");  // the latest frame, from the snapshot
  EXPECT_EQ(got[1]["snapshot"], true);
  EXPECT_GE(got[1]["sequence"].get<int>(), 3);  // the capture had been running for 0.4 s
  EXPECT_EQ(got[2]["type"], "frame");  // then live, strictly newer
  EXPECT_EQ(got[2]["sequence"].get<int>(), got[1]["sequence"].get<int>() + 1);
  EXPECT_LT(elapsed_ms, 5000.0);  // the next periodic SessionInfo would be ~60 s away
  capture.signal(SIGTERM);
  EXPECT_EQ(capture.wait(1000), 0);
  EXPECT_NE(capture.err().find("snapshots served 1"), std::string::npos) << capture.err();
}

TEST(CaptureListen, GarbageAndWrongSchemaAreCountedAndSkipped) {
  const int port = freePortPair();
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  zmq::context_t context(1);
  zmq::socket_t pub(context, zmq::socket_type::xpub);  // XPUB: we see the listener subscribe
  pub.set(zmq::sockopt::linger, 1000);
  pub.bind(ep);
  ChildProcess listen("listen", {kBinary, "listen", ep, "--json", "--no-state", "--count", "3", "--timeout", "10"});
  zmq::message_t subscription;
  zmq::pollitem_t item{pub.handle(), 0, ZMQ_POLLIN, 0};
  ASSERT_EQ(zmq::poll(&item, 1, std::chrono::milliseconds(10000)), 1) << "listener never subscribed";
  ASSERT_TRUE(pub.recv(subscription));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));

  auto send = [&](std::vector<std::string> frames) {
    for (std::size_t i = 0; i < frames.size(); ++i)
      pub.send(zmq::buffer(frames[i]), i + 1 < frames.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
  };
  aspace::proto::MarkerFrame frame;
  aspace::stream::WireCodec::stamp(frame);
  frame.set_session("s");
  frame.set_epoch(1);
  frame.add_xyz(0.5f);
  frame.add_xyz(0.25f);
  frame.add_xyz(1.0f);
  frame.add_missing(false);
  auto good = [&](int seq) {
    frame.set_sequence(seq);
    frame.set_frame(seq);
    return frame.SerializeAsString();
  };
  // Garbage: one frame only; unknown topic; unparseable payload; three frames.
  send({"just one frame"});
  send({"weather/s", good(0)});
  send({"frames/s", "\xff\xff\xff\xff\xff\xff"});
  send({"frames/s", good(0), "extra"});
  // Wrong schema: a future major; a PhaseEvent of another session on this session's frames topic.
  aspace::proto::MarkerFrame future = frame;
  future.mutable_schema()->set_major(2);
  send({"frames/s", future.SerializeAsString()});
  aspace::proto::PhaseEvent event;
  aspace::stream::WireCodec::stamp(event);
  event.set_session("t");
  event.mutable_stride()->set_stride(1);
  send({"frames/s", event.SerializeAsString()});
  for (int seq = 0; seq < 3; ++seq) send({"frames/s", good(seq)});

  ASSERT_EQ(listen.wait(10000), 0) << listen.err();
  const auto got = jsonLines(listen.out());
  ASSERT_EQ(got.size(), 3u);
  for (int seq = 0; seq < 3; ++seq) {
    EXPECT_EQ(got[seq]["type"], "frame");
    EXPECT_EQ(got[seq]["sequence"], seq);
    EXPECT_EQ(got[seq]["markers"], 1);
  }
  const json stats = lastStats(listen);
  EXPECT_EQ(stats["garbage"], 4) << stats.dump();
  EXPECT_EQ(stats["wrong_schema"], 2) << stats.dump();
  EXPECT_EQ(stats["decoded"], 3) << stats.dump();
}

TEST(CaptureListen, SigtermStopsEachProcessCleanlyWithinASecond) {
  const int port = freePortPair();
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  ChildProcess capture("capture", {kBinary, "capture", kWalk1, kWalk2, "--publish", ep, "--loop"});
  ChildProcess listen("listen", {kBinary, "listen", ep, "--json"});
  ASSERT_TRUE(capture.waitForErr("publishing 2 session(s)", 5000)) << capture.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  for (ChildProcess* p : {&capture, &listen}) {
    const auto t0 = std::chrono::steady_clock::now();
    p->signal(SIGTERM);
    EXPECT_EQ(p->wait(1000), 0) << p->err();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  }
  EXPECT_NE(capture.err().find("stopped by signal"), std::string::npos) << capture.err();
  EXPECT_GT(jsonLines(listen.out()).size(), 10u);  // it did receive while running
  EXPECT_EQ(lastStats(listen)["interrupted"], true);
  // SIGINT too.
  ChildProcess again("listen", {kBinary, "listen", ep});
  ASSERT_TRUE(again.waitForHandler(SIGINT, 10000)) << again.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  again.signal(SIGINT);
  EXPECT_EQ(again.wait(1000), 0) << again.err();
}

TEST(CaptureListen, ListenerRecoversWhenCaptureRestarts) {
  // Paced by what the processes say, not by fixed sleeps: on a loaded CI machine (or under ASan) a
  // capture can take seconds to start, and a fixed window once missed the second run entirely.
  const int port = freePortPair();
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  ChildProcess listen("listen", {kBinary, "listen", ep, "--json", "--no-state", "--timeout", "60"});
  {
    ChildProcess first("capture1", {kBinary, "capture", kWalk1, "--publish", ep, "--loop", "--speed", "2"});
    ASSERT_TRUE(first.waitForErr("publishing 1 session(s)", 20000)) << first.err();
    const auto t_first = std::chrono::steady_clock::now();
    // Its SessionInfo (the one at start may go before the listener has connected; the heartbeat
    // follows within a second).
    while (listen.out().find("\"type\":\"session\"") == std::string::npos &&
           std::chrono::steady_clock::now() - t_first < std::chrono::seconds(20))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    first.signal(SIGTERM);
    ASSERT_EQ(first.wait(5000), 0) << first.err();
  }
  const std::size_t before_restart = listen.out().size();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ChildProcess second("capture2", {kBinary, "capture", kWalk1, "--publish", ep, "--loop", "--speed", "2"});
  ASSERT_TRUE(second.waitForErr("publishing 1 session(s)", 20000)) << second.err();
  // The second run's SessionInfo (sent at start and every second) and 60 lines after it.
  const auto t0 = std::chrono::steady_clock::now();
  auto secondRunSeen = [&] {
    const std::string out = listen.out();
    if (out.size() <= before_restart) return false;
    const auto info = out.find("\"type\":\"session\"", before_restart);
    return info != std::string::npos && std::count(out.begin() + long(info), out.end(), '\n') >= 60;
  };
  while (!secondRunSeen() &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  listen.signal(SIGTERM);
  ASSERT_EQ(listen.wait(5000), 0) << listen.err();
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait(5000), 0);
  std::uint64_t epoch = 0;
  int epochs = 0, after_restart = 0;
  for (const auto& j : jsonLines(listen.out())) {
    if (j["type"] == "session" && j["epoch"].get<std::uint64_t>() != epoch) {
      epoch = j["epoch"];
      ++epochs;
    }
    if (j["type"] == "frame" && epochs == 2) ++after_restart;
  }
  EXPECT_EQ(epochs, 2) << "SessionInfo of both runs";
  EXPECT_GT(after_restart, 20);
  EXPECT_EQ(lastStats(listen)["restarts"], 1) << listen.err();
}

TEST(CaptureListen, BadInputIsAClearErrorNotACrash) {
  struct Case {
    std::vector<std::string> args;
    std::string message;
    int status = 1;  // 1: a file that cannot be used; 2: the command line is wrong (README, "Exit status")
  };
  const int port = freePortPair();
  const std::string ep = std::to_string(port);
  const std::vector<Case> cases = {
      {{"capture", "/no/such/walk.trc", "--publish", ep}, "error: /no/such/walk.trc: no such file"},
      {{"capture", std::string(ASPACE_DATA_DIR) + "/SOURCES.md", "--publish", ep},
       "SOURCES.md: unsupported format; expected .c3d, .trc, .amc or .bvh"},
      {{"capture", std::string(ASPACE_DATA_DIR) + "/c3d/btk/Empty.c3d", "--publish", ep}, "Empty.c3d: file is empty"},
      {{"capture", kWalk1, kWalk1, "--publish", ep}, "session 'subject01_walk1' given twice", 2},
      {{"capture", kWalk1, "--session", "a", "--session", "b", "--publish", ep}, "--session given 2 times for 1 files", 2},
      {{"capture", kWalk1, "--session", "a b", "--publish", ep}, "session 'a b': expected 1-64 characters", 2},
      {{"capture", kWalk1, "--publish", "somewhere"}, "endpoint 'somewhere': expected a port (5555), tcp://HOST:PORT", 2},
      {{"listen", "tcp://127.0.0.1:" + ep, "--session", "a/b"}, "--session 'a/b': expected 1-64 characters", 2},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv{kBinary};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    ChildProcess p("bad", argv);
    EXPECT_EQ(p.wait(5000), c.status) << c.message;
    EXPECT_NE(p.err().find(c.message), std::string::npos) << "expected '" << c.message << "' in: " << p.err();
  }
  // An endpoint already bound by another capture.
  ChildProcess first("capture", {kBinary, "capture", kWalk1, "--publish", ep, "--loop"});
  ASSERT_TRUE(first.waitForErr("publishing", 5000)) << first.err();
  ChildProcess second("capture", {kBinary, "capture", kWalk1, "--publish", ep});
  EXPECT_EQ(second.wait(5000), 1);
  EXPECT_NE(second.err().find("cannot bind publisher to tcp://127.0.0.1:" + ep + ": Address already in use"),
            std::string::npos)
      << second.err();
  first.signal(SIGTERM);
  EXPECT_EQ(first.wait(1000), 0);
}
}  // namespace ASPACE_TEST_FILE
