// The real `aspace capture`, `aspace online` and `aspace listen` processes over real TCP loopback
// sockets, tracking CMU subject 35 with a model of subject 07 only: events in order per stride,
// late join through the online stage's state endpoint, sequence gaps and garbage from a
// misbehaving publisher, restarts of capture and online stage, clean stops on SIGINT / SIGTERM.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <map>
#include <set>
#include <thread>
#include <zmq.hpp>

#include "OnlineFixture.h"
#include "common/NodePackages.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/stream/Publisher.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using aspace::test::lines;
using nlohmann::json;

namespace {
const std::string kBinary = ASPACE_BINARY;

std::vector<json> jsonLines(const std::string& text) {
  std::vector<json> out;
  for (const auto& line : lines(text))
    if (line.starts_with("{")) out.push_back(json::parse(line));
  return out;
}
json onlineStats(const ChildProcess& online) {
  for (const auto& j : jsonLines([&] {
         std::string s;
         for (const auto& l : lines(online.err()))
           if (auto at = l.find('{'); at != std::string::npos) s += l.substr(at) + "\n";
         return s;
       }()))
    if (j["type"] == "online-stats") return j;
  return json();
}
std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }
}  // namespace

TEST(OnlinePipeline, EventsComeInOrderOncePerStrideAndLateJoinersGetStateAtOnce) {
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  const int cap = freePortPair(), onl = freePortPair();
  ChildProcess capture("capture", {kBinary, "capture", aspace::test::kCmu + "35_01.amc", "--publish", ep(cap), "--loop",
                                   "--speed", "4", "--quiet"});
  ChildProcess online("online", {kBinary, "online", "--model", model, "--frames", ep(cap), "--publish", ep(onl)});
  ASSERT_TRUE(online.waitForErr("publishing on", 10000)) << online.err();
  ChildProcess listen("listen", {kBinary, "listen", ep(onl), "--json", "--events-only", "--count", "120", "--timeout", "30"});
  ASSERT_EQ(listen.wait(40000), 0) << listen.err();
  const auto events = jsonLines(listen.out());
  ASSERT_EQ(events.size(), 120u);
  // Between two stride completions with no tracking change, the 5 key-frames in order, once each;
  // each completion is followed by one summary of the same stride.
  int clean = 0, summaries = 0;
  std::vector<int> since_stride;
  bool have_stride = false, tracking_changed = false;
  std::int64_t last_stride = -1;
  bool expect_first = false, seen_lock = false;  // the listener may join after the first lock
  int strides_checked = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const json& e = events[i];
    EXPECT_EQ(e["session"], "35_01");
    if (e["type"] == "tracking") tracking_changed = true;
    if (e["type"] == "keyframe") since_stride.push_back(e["keyframe"].get<int>());
    if (e["type"] == "summary") {
      ++summaries;
      EXPECT_EQ(e["stride"].get<std::int64_t>(), last_stride);
    }
    if (e["type"] == "tracking" && e["to"] == "locked") expect_first = true;
    if (e["type"] == "stride") {
      // Every stride measured from its start to its end; the first after (re)acquisition flagged.
      EXPECT_GT(e["duration_s"].get<double>(), 0.2) << e.dump();
      EXPECT_GT(e["cadence_steps_per_min"].get<double>(), 0.0) << e.dump();
      if (seen_lock) EXPECT_EQ(e["first_after_acquisition"].get<bool>(), expect_first) << e.dump();
      seen_lock = seen_lock || expect_first;
      ++strides_checked;
      expect_first = false;
      const std::int64_t s = e["stride"].get<std::int64_t>();
      if (last_stride >= 0 && !e["first_after_acquisition"].get<bool>()) {
        EXPECT_EQ(s, last_stride + 1);
      }
      last_stride = s;
      if (have_stride && !tracking_changed) {
        // The key-frame at phase 0 may land just after the completion: compare cyclically.
        std::vector<int> expected{0, 1, 2, 3, 4};
        std::vector<int> got = since_stride;
        if (!got.empty() && got.front() != 0) std::rotate(got.begin(), got.begin() + (got.size() - 1), got.end());
        EXPECT_EQ(got, expected) << "stride " << s;
        ++clean;
      }
      have_stride = true;
      tracking_changed = false;
      since_stride.clear();
    }
  }
  EXPECT_GE(clean, 3);
  EXPECT_GE(summaries, 5);
  EXPECT_GE(strides_checked, 5);

  // Foot events (wire 1.1): every foot strikes and lifts off in turn (strike, off, strike, ...),
  // and between two strikes of one foot the other foot strikes once. Their times are on the file's
  // clock, so the loop seam (which restarts the detectors) shows as a jump back by most of the
  // file's 3 s; it, or a tracking change, starts the check afresh.
  std::map<std::string, int> foot_events;
  std::map<std::string, std::string> last_kind;  // per foot
  std::map<std::string, double> last_time;       // per foot and kind
  int strikes_since[2] = {-1, -1};               // of the other foot, since this foot's strike
  int alternations = 0;
  double last_foot_time = -1e9;
  auto afresh = [&] {
    last_kind.clear();
    last_time.clear();
    strikes_since[0] = strikes_since[1] = -1;
  };
  for (const json& e : events) {
    if (e["type"] == "tracking") {
      afresh();
      continue;
    }
    if (e["type"] != "foot") continue;
    const std::string foot = e["foot"], kind = e["kind"];
    ASSERT_TRUE(foot == "right" || foot == "left") << e.dump();
    ASSERT_TRUE(kind == "strike" || kind == "off") << e.dump();
    ASSERT_TRUE(e["time_s"].is_number()) << e.dump();
    if (e["time_s"].get<double>() < last_foot_time - 1.0) afresh();  // the loop seam
    last_foot_time = e["time_s"].get<double>();
    ++foot_events[foot + " " + kind];
    if (last_kind.count(foot)) {
      EXPECT_NE(last_kind[foot], kind) << "two " << kind << "s of the " << foot << " foot in a row";
    }
    last_kind[foot] = kind;
    const std::string key = foot + " " + kind;
    if (last_time.count(key)) {
      EXPECT_GT(e["time_s"].get<double>(), last_time[key]) << e.dump();
    }
    last_time[key] = e["time_s"].get<double>();
    if (kind == "strike") {
      const int self = foot == "right" ? 0 : 1;
      if (strikes_since[self] >= 0) {
        EXPECT_EQ(strikes_since[self], 1) << foot << " strike at " << e["time_s"];
        ++alternations;
      }
      strikes_since[self] = 0;
      if (strikes_since[1 - self] >= 0) ++strikes_since[1 - self];
    }
  }
  for (const char* key : {"right strike", "right off", "left strike", "left off"}) EXPECT_GE(foot_events[key], 3) << key;
  EXPECT_GE(alternations, 4);

  // Late joiner: the snapshot holds SessionInfo and the latest PhaseState of the session.
  ChildProcess late("late", {kBinary, "listen", ep(onl), "--json", "--count", "2", "--timeout", "5"});
  ASSERT_EQ(late.wait(10000), 0) << late.err();
  const auto got = jsonLines(late.out());
  ASSERT_EQ(got.size(), 2u);
  std::set<std::string> kinds;
  for (const auto& j : got) {
    EXPECT_TRUE(j.value("snapshot", false)) << j.dump();
    kinds.insert(j["type"].get<std::string>());
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"session", "phase"}));

  online.signal(SIGINT);
  ASSERT_EQ(online.wait(2000), 0) << online.err();
  const json stats = onlineStats(online);
  EXPECT_EQ(stats["stopped_by_signal"], true);
  EXPECT_EQ(stats["frames_lost"], 0);
  EXPECT_EQ(stats["garbage"], 0);
  EXPECT_GT(stats["frames_processed"].get<int>(), 200);
  EXPECT_GE(stats["pass_resets"].get<int>(), 3) << "each loop of the file restarts tracking";
  capture.signal(SIGTERM);
  EXPECT_EQ(capture.wait(2000), 0);
}

TEST(OnlinePipeline, GapsAndGarbageAreCountedAndSkipped) {
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  const int cap = freePortPair(), onl = freePortPair();
  // A misbehaving capture: real frames of 35_02, with 9 frames dropped in 3 gaps, plus garbage.
  zmq::context_t context(1);
  aspace::stream::Publisher pub(context, ep(cap));
  ChildProcess online("online", {kBinary, "online", "--model", model, "--frames", ep(cap), "--frames-state", "-",
                                 "--publish", ep(onl)});
  ASSERT_TRUE(online.waitForErr("publishing on", 10000)) << online.err();
  ASSERT_GT(pub.pollSubscriptions(5000), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto rec = aspace::acquisition::readRecording(aspace::test::kCmu + "35_02.amc");
  const aspace::acquisition::FileFrameSource src(rec, 30.0);
  auto info = src.sessionInfo("walk", false);
  info.set_epoch(7);
  ASSERT_TRUE(pub.publish(info));
  int sent = 0;
  for (int k = 0; k < src.framesPerPass(); ++k) {
    if (k == 20 || k == 21 || k == 40 || k == 41 || k == 42 || (k >= 60 && k < 64)) continue;
    aspace::proto::MarkerFrame f;
    src.fill(k, 0, f);
    f.set_session("walk");
    f.set_epoch(7);
    f.set_sequence(k);
    ASSERT_TRUE(pub.publish(f));
    ++sent;
    if (k % 25 == 0) {
      pub.sendRaw("frames/walk", "not a protobuf \xff\xff");
      aspace::proto::SessionInfo future = info;
      future.mutable_schema()->set_major(2);
      pub.sendRaw("session/walk", future.SerializeAsString());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  online.signal(SIGTERM);
  ASSERT_EQ(online.wait(2000), 0) << online.err();
  const json stats = onlineStats(online);
  EXPECT_EQ(stats["frames_processed"], sent) << online.err();
  EXPECT_EQ(stats["gaps"], 3);
  EXPECT_EQ(stats["frames_lost"], 9);
  EXPECT_EQ(stats["garbage"], 5);
  EXPECT_EQ(stats["wrong_schema"], 5);
}

TEST(OnlinePipeline, RestartsInAnyOrderRecover) {
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  const int cap = freePortPair(), onl = freePortPair();
  const std::vector<std::string> capture_argv{kBinary, "capture", aspace::test::kCmu + "35_03.amc", "--publish",
                                              ep(cap), "--loop", "--quiet"};
  const std::vector<std::string> online_argv{kBinary, "online", "--model", model, "--frames", ep(cap), "--publish", ep(onl)};
  // Listener first, then online, then capture: nothing has to start in order.
  ChildProcess listen("listen", {kBinary, "listen", ep(onl), "--json", "--timeout", "30"});
  auto online = std::make_unique<ChildProcess>("online", online_argv);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto capture = std::make_unique<ChildProcess>("capture", capture_argv);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  // Capture restarts: the online stage sees a new epoch and resets that session.
  capture->signal(SIGTERM);
  ASSERT_EQ(capture->wait(2000), 0);
  capture = std::make_unique<ChildProcess>("capture", capture_argv);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  // Online stage restarts: the listener sees a new epoch of phase states.
  online->signal(SIGTERM);
  ASSERT_EQ(online->wait(2000), 0) << online->err();
  const json first = onlineStats(*online);
  EXPECT_EQ(first["capture_restarts"], 1) << online->err();
  online = std::make_unique<ChildProcess>("online", online_argv);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  listen.signal(SIGINT);
  ASSERT_EQ(listen.wait(2000), 0);
  // Phase states of both runs of the online stage: its sequence starts again at 0.
  int resets = 0, phases_after = 0;
  std::int64_t previous = -1;
  for (const auto& j : jsonLines(listen.out())) {
    if (j["type"] != "phase") continue;
    const std::int64_t seq = j["sequence"].get<std::int64_t>();
    if (previous >= 0 && seq < previous) {
      ++resets;
      phases_after = 0;
    }
    previous = seq;
    ++phases_after;
  }
  EXPECT_EQ(resets, 1);
  EXPECT_GT(phases_after, 20);
  EXPECT_GE(jsonLines(listen.err()).back()["restarts"].get<int>(), 1) << listen.err();
  online->signal(SIGTERM);
  EXPECT_EQ(online->wait(2000), 0);
  capture->signal(SIGINT);
  EXPECT_EQ(capture->wait(2000), 0);
}

// The client examples against the live chain, each with the contract from `aspace proto` (no
// protoc, no build tree): examples/python/subscribe.py (Debian python3-zmq, python3-protobuf) and
// examples/node/subscribe.js (npm zeromq + protobufjs, installed by `npm ci` from its lock file).
TEST(OnlinePipeline, PythonSubscriberGetsPhaseStatesAndEventsOfTheLiveStage) {
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  const std::string python_dir = std::string(::testing::TempDir()) + "aspace_py_" + std::to_string(::getpid());
  ChildProcess proto("proto", {kBinary, "proto", "--python", python_dir});
  ASSERT_EQ(proto.wait(10000), 0) << proto.err();
  const int cap = freePortPair(), onl = freePortPair();
  ChildProcess capture("capture", {kBinary, "capture", aspace::test::kCmu + "35_02.amc", "--publish", ep(cap), "--loop",
                                   "--speed", "2", "--quiet"});
  ChildProcess online("online", {kBinary, "online", "--model", model, "--frames", ep(cap), "--publish", ep(onl)});
  ASSERT_TRUE(online.waitForErr("publishing on", 10000)) << online.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the state endpoint has the session by now
  ChildProcess python("python", {"/usr/bin/python3", std::string(ASPACE_SOURCE_DIR) + "/examples/python/subscribe.py",
                                 ep(onl), ep(cap), "--count", "300", "--timeout", "20", "--proto", python_dir});
  ASSERT_EQ(python.wait(30000), 0) << python.err();
  std::filesystem::remove_all(python_dir);
  const auto out = lines(python.out());
  int snapshot = 0, frames = 0, phases = 0, keyframes = 0, strides = 0;
  for (const auto& l : out) {
    snapshot += l.starts_with("snapshot ");
    frames += l.starts_with("frame 35_02 ");
    phases += l.starts_with("phase 35_02 ");
    keyframes += l.starts_with("event 35_02 keyframe ");
    if (l.starts_with("event 35_02 stride ")) {
      ++strides;
      const auto at = l.find("duration_s=");
      ASSERT_NE(at, std::string::npos) << l;
      EXPECT_GT(std::stod(l.substr(at + 11)), 0.2) << l;
    }
  }
  EXPECT_EQ(snapshot, 2) << "SessionInfo from both state endpoints at once\n" << python.out();
  EXPECT_GE(frames, 100);
  EXPECT_GE(phases, 100);
  EXPECT_GE(keyframes, 5);
  EXPECT_GE(strides, 1);
  EXPECT_NE(python.err().find("skipped garbage=0 wrong_schema=0"), std::string::npos) << python.err();
  online.signal(SIGTERM);
  EXPECT_EQ(online.wait(2000), 0);
  capture.signal(SIGTERM);
  EXPECT_EQ(capture.wait(2000), 0);
}

TEST(OnlinePipeline, NodeSubscriberGetsEveryFieldOfTheLiveStage) {
  if (!aspace::test::haveNode()) {
    if (aspace::test::underCi()) FAIL() << "node and npm are needed under CI=true (scripts/install-deps installs them)";
    GTEST_SKIP() << "node and npm are not installed (scripts/install-deps installs them)";
  }
  std::string why;
  const std::string modules = aspace::test::nodeModules("examples/node", &why);
  ASSERT_FALSE(modules.empty()) << why;
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  const std::string descriptor = std::string(::testing::TempDir()) + "aspace_wire_" + std::to_string(::getpid()) + ".desc";
  ChildProcess proto("proto", {kBinary, "proto", "--descriptor", descriptor});
  ASSERT_EQ(proto.wait(10000), 0) << proto.err();
  const int cap = freePortPair(), onl = freePortPair();
  ChildProcess capture("capture", {kBinary, "capture", aspace::test::kCmu + "35_02.amc", "--publish", ep(cap), "--loop",
                                   "--speed", "4", "--quiet"});
  ChildProcess online("online", {kBinary, "online", "--model", model, "--frames", ep(cap), "--publish", ep(onl)});
  ASSERT_TRUE(online.waitForErr("publishing on", 10000)) << online.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ChildProcess node("node", {"/usr/bin/env", "node", std::string(ASPACE_SOURCE_DIR) + "/examples/node/subscribe.js", ep(onl),
                             ep(cap), "--descriptor", descriptor, "--json", "--count", "500", "--timeout", "20"},
                    {"NODE_PATH=" + modules});
  ASSERT_EQ(node.wait(40000), 0) << node.err();
  std::filesystem::remove(descriptor);
  int snapshots = 0, frames = 0, phases = 0, keyframes = 0, strides = 0;
  std::set<int> keyframe_indices;
  for (const auto& j : jsonLines(node.out())) {
    if (j.value("snapshot", false)) {
      ++snapshots;
      EXPECT_EQ(j["session"], "35_02");
      EXPECT_GT(j["labels"].size(), 20u);
      continue;
    }
    EXPECT_EQ(j["schema"]["major"], 1) << j.dump();
    if (j["kind"] == "frames") {
      ++frames;
      EXPECT_EQ(j["xyz"].size(), 3 * j["missing"].size());
    } else if (j["kind"] == "phase") {
      ++phases;
      EXPECT_EQ(j["status"].get<std::string>().rfind("TRACKING_", 0), 0u) << "enum names as in wire.proto";
      EXPECT_TRUE(j.contains("frame_sequence") && j.contains("pass") && j.contains("aspace")) << j.dump();
    } else if (j["kind"] == "events" && j.contains("keyframe")) {
      ++keyframes;
      ASSERT_TRUE(j["keyframe"].contains("index")) << "defaults included: key-frame 0 has an index" << j.dump();
      keyframe_indices.insert(j["keyframe"]["index"].get<int>());
    } else if (j["kind"] == "events" && j.contains("stride")) {
      ++strides;
      EXPECT_GT(j["stride"]["duration_s"].get<double>(), 0.2) << j.dump();
    }
  }
  EXPECT_EQ(snapshots, 2) << node.out();
  EXPECT_GE(frames, 100);
  EXPECT_GE(phases, 100);
  EXPECT_GE(keyframes, 5);
  EXPECT_TRUE(keyframe_indices.count(0)) << "key-frame 0 seen with its index";
  EXPECT_GE(strides, 1);
  EXPECT_NE(node.err().find("skipped garbage=0 wrong_schema=0"), std::string::npos) << node.err();
  online.signal(SIGTERM);
  EXPECT_EQ(online.wait(2000), 0);
  capture.signal(SIGTERM);
  EXPECT_EQ(capture.wait(2000), 0);
}

TEST(OnlineDemo, TrainsCachesAndRunsTheLivePipelineInOneCommand) {
  const std::string cache = std::string(::testing::TempDir()) + "aspace_demo_cache_" + std::to_string(::getpid());
  for (int run = 0; run < 2; ++run) {
    ChildProcess demo("demo", {kBinary, "demo", "--seconds", "4", "--http", "127.0.0.1:0"}, {"XDG_CACHE_HOME=" + cache});
    ASSERT_EQ(demo.wait(60000), 0) << demo.out() << demo.err();
    const std::string out = demo.out();
    // The live monitor page is served too, and its URL printed.
    EXPECT_TRUE(std::regex_search(out, std::regex("demo: live monitor at http://127\\.0\\.0\\.1:[0-9]+/"))) << out;
    EXPECT_NE(out.find(run == 0 ? "demo: training on 25 CMU walks" : "(cached)"), std::string::npos) << out;
    EXPECT_NE(out.find("demo summary"), std::string::npos) << out;
    for (const char* session : {"  02_01: ", "  02_02: "}) {
      const auto at = out.find(session);
      ASSERT_NE(at, std::string::npos) << out;
      const std::string line = out.substr(at, out.find('\n', at) - at);
      EXPECT_EQ(line.find(" 0 strides"), std::string::npos) << line;
      EXPECT_NE(line.find("phase states"), std::string::npos) << line;
    }
    EXPECT_NE(out.find("key-frame"), std::string::npos);
  }
  EXPECT_TRUE(std::filesystem::exists(cache + "/aspace/demo-cmu-07-35.aspace"));
  std::filesystem::remove_all(cache);
}

TEST(OnlineCommand, RejectsBadStageOptionsNamingThem) {
  // Each option out of range, of the wrong type, empty or absurdly large: exit code non-zero and
  // stderr names the option, before any socket is bound or model read.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--hold-us", "-1"},       {"--hold-us", "99999999999"}, {"--hold-us", ""},       {"--hold-us", "1ms"},
      {"--publish-batch", "0"},  {"--publish-batch", "5000"},  {"--publish-batch", "x"}, {"--realtime", "0"},
      {"--realtime", "100"},     {"--realtime", "high"}};
  for (const auto& [option, value] : bad) {
    ChildProcess p("online", {kBinary, "online", "--model", "/no/such.model", "--frames", "tcp://127.0.0.1:1",
                              "--publish", "tcp://127.0.0.1:0", option, value});
    const auto rc = p.wait(10000);
    ASSERT_TRUE(rc.has_value()) << option << " " << value << ": did not exit";
    EXPECT_NE(*rc, 0) << option << " " << value;
    EXPECT_NE(p.err().find(option), std::string::npos) << option << " '" << value << "': " << p.err();
  }
}
}  // namespace ASPACE_TEST_FILE
