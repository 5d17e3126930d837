// Two sharded online stages behind one `aspace proxy`, fed by two captures of 100 sessions each,
// all real processes over loopback (issue 20): every one of the 200 sessions is tracked by exactly
// one stage, the one its name hashes to; no session is lost or tracked twice; each stage's input is
// its own sessions' frames only (the proxy's XPUB routes by the stage's per-session subscriptions);
// each stage in turn is stopped and restarted and takes its sessions again. And the proxy's state
// endpoint holds every upstream's. No sleeps: each step waits until the stage's own state endpoint
// holds a phase state for every session of its shard.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "ChildProcess.h"
#include "OnlineFixture.h"
#include "aspace/stream/Shard.h"
#include "aspace/stream/StateClient.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::stream::Shard;
using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using aspace::test::lines;
using nlohmann::json;

namespace {
const std::string kBinary = ASPACE_BINARY;
const std::string kWalk = std::string(ASPACE_DATA_DIR) + "/amc/cmu/35_01.amc";
constexpr int kSessionsPerCapture = 100;

std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }
// Equal lengths, so no name is a prefix of another (ZeroMQ matches prefixes).
std::string sessionName(int k) {
  const std::string digits = std::to_string(k);
  return "walker-" + std::string(3 - digits.size(), '0') + digits;
}

std::vector<std::string> captureArgs(int port, int first) {
  std::vector<std::string> argv{kBinary, "capture"};
  for (int k = 0; k < kSessionsPerCapture; ++k) argv.push_back(kWalk);
  for (int k = 0; k < kSessionsPerCapture; ++k) {
    argv.push_back("--session");
    argv.push_back(sessionName(first + k));
  }
  for (const char* a : {"--loop", "--quiet", "--publish"}) argv.push_back(a);
  argv.push_back(ep(port));
  return argv;
}

struct StageRun {
  std::set<std::string> sessions;  // tracked with frames
  json stats;
};

// The sessions a stopped stage tracked (its closing "online: NAME: marker set ..., F frames" lines).
StageRun stageRun(const ChildProcess& stage) {
  StageRun run;
  const std::regex summary(R"(^online: ([A-Za-z0-9._-]+): marker set \S+, (\d+) frames)");
  for (const auto& line : lines(stage.err())) {
    std::smatch m;
    if (std::regex_search(line, m, summary) && std::stoi(m[2]) > 0) run.sessions.insert(m[1]);
    if (line.starts_with("online: {")) run.stats = json::parse(line.substr(8));
  }
  return run;
}

/// The sessions with a phase state on a state endpoint (one snapshot request).
std::set<std::string> phasesOn(zmq::context_t& context, const std::string& state) {
  aspace::stream::StateClient client(context);
  std::vector<aspace::stream::Envelope> entries;
  std::set<std::string> out;
  if (client.fetch(state, "", 1000, entries) != aspace::stream::SnapshotStatus::Ok) return out;
  for (const auto& e : entries)
    if (e.topic.kind == aspace::stream::TopicKind::Phase) out.insert(e.topic.session);
  return out;
}

/// A sharded stage of the proxy's, stopped by SIGTERM when the test has seen what it needs.
class Stage {
 public:
  Stage(const std::string& model, int proxy, int shard, int run)
      : port_(freePortPair()),
        process_("stage" + std::to_string(shard) + "-run" + std::to_string(run),
                 {kBinary, "online", "--model", model, "--frames", ep(proxy), "--publish", ep(port_), "--shard",
                  std::to_string(shard) + "/2"}) {}
  /// Until the stage's state endpoint holds a phase state of every session in `want`.
  bool waitUntilTracking(zmq::context_t& context, const std::set<std::string>& want, int timeout_ms) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < until) {
      const auto have = phasesOn(context, ep(port_ + 1));
      if (std::includes(have.begin(), have.end(), want.begin(), want.end())) return true;
      if (process_.wait(0)) return false;  // it ended
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  StageRun stop() {
    EXPECT_TRUE(process_.waitForHandler(SIGTERM, 10000));
    process_.signal(SIGTERM);
    EXPECT_EQ(process_.wait(20000), 0) << process_.err();
    return stageRun(process_);
  }
  std::string err() const { return process_.err(); }

 private:
  int port_;
  ChildProcess process_;
};
}  // namespace

TEST(ShardProxy, TwoStagesBehindOneProxyTrackEachOf200SessionsExactlyOnceThroughRestarts) {
  const std::string& model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  std::map<int, std::set<std::string>> expected;
  std::set<std::string> everyone;
  for (int k = 0; k < 2 * kSessionsPerCapture; ++k) {
    expected[Shard::of(sessionName(k), 2)].insert(sessionName(k));
    everyone.insert(sessionName(k));
  }
  ASSERT_FALSE(expected[1].empty());
  ASSERT_FALSE(expected[2].empty());

  const int capture_a = freePortPair(), capture_b = freePortPair(), proxy = freePortPair();
  ChildProcess capture1("capture-a", captureArgs(capture_a, 0));
  ChildProcess capture2("capture-b", captureArgs(capture_b, kSessionsPerCapture));
  ChildProcess bus("proxy", {kBinary, "proxy", "--from", ep(capture_a), ep(capture_b), "--publish", ep(proxy)});
  ASSERT_TRUE(bus.waitForErr("proxy: from", 20000)) << bus.err();
  zmq::context_t context(1);
  constexpr int kReadyMs = 30000;  // a loaded 2-core box: ~2 s each when idle
  // Both stages; then stage 1 stopped and started again while stage 2 runs, then stage 2 the same.
  std::vector<StageRun> runs1, runs2;
  auto stage1 = std::make_unique<Stage>(model, proxy, 1, 1);
  auto stage2 = std::make_unique<Stage>(model, proxy, 2, 1);
  ASSERT_TRUE(stage1->waitUntilTracking(context, expected[1], kReadyMs)) << stage1->err();
  ASSERT_TRUE(stage2->waitUntilTracking(context, expected[2], kReadyMs)) << stage2->err();
  runs1.push_back(stage1->stop());
  stage1 = std::make_unique<Stage>(model, proxy, 1, 2);
  ASSERT_TRUE(stage1->waitUntilTracking(context, expected[1], kReadyMs)) << stage1->err();
  runs2.push_back(stage2->stop());
  stage2 = std::make_unique<Stage>(model, proxy, 2, 2);
  ASSERT_TRUE(stage2->waitUntilTracking(context, expected[2], kReadyMs)) << stage2->err();
  runs1.push_back(stage1->stop());
  runs2.push_back(stage2->stop());

  for (const auto& [shard, runs] : {std::pair{1, &runs1}, std::pair{2, &runs2}}) {
    for (const StageRun& run : *runs) {
      EXPECT_EQ(run.sessions, expected[shard]) << "shard " << shard;  // every one, none of the other shard
      ASSERT_TRUE(run.stats.is_object());
      EXPECT_EQ(run.stats["sessions"], run.sessions.size());  // none created beyond its shard
      EXPECT_EQ(run.stats["frames_other_shard"], 0);  // the proxy sent it only its own sessions' frames
      EXPECT_EQ(run.stats["frames_received"], run.stats["frames_processed"]);
      EXPECT_EQ(run.stats["frames_lost"], 0);
      EXPECT_GT(run.stats["infos_other_shard"], 0);  // it saw the others' SessionInfos, and ignored them
    }
  }
  // Together: all 200, none twice.
  std::set<std::string> both = runs1.back().sessions, overlap;
  both.insert(runs2.back().sessions.begin(), runs2.back().sessions.end());
  std::set_intersection(runs1.back().sessions.begin(), runs1.back().sessions.end(), runs2.back().sessions.begin(),
                        runs2.back().sessions.end(), std::inserter(overlap, overlap.begin()));
  EXPECT_EQ(both, everyone);
  EXPECT_TRUE(overlap.empty());

  // The proxy's state endpoint answers with the sessions of both captures.
  ChildProcess listen("listen", {kBinary, "listen", ep(proxy), "--json", "--count", "100000", "--timeout", "1"});
  ASSERT_EQ(listen.wait(15000), 3) << listen.err();  // --count not reached: it printed the snapshot and 1 s of live
  const auto stats = json::parse(lines(listen.err()).back().substr(lines(listen.err()).back().find('{')));
  EXPECT_EQ(stats["snapshot"], "ok");
  EXPECT_GE(stats["snapshot_entries"], 2 * 2 * kSessionsPerCapture);  // session/ and frames/ of each

  ASSERT_TRUE(bus.waitForHandler(SIGTERM, 5000));
  bus.signal(SIGTERM);
  ASSERT_EQ(bus.wait(5000), 0);
  const auto proxy_line = lines(bus.err()).back();
  const json proxy_stats = json::parse(proxy_line.substr(proxy_line.find('{')));
  EXPECT_EQ(proxy_stats["garbage"], 0);
  EXPECT_EQ(proxy_stats["upstream_lost"], 0);
  EXPECT_EQ(proxy_stats["send_failures"], 0);
  EXPECT_EQ(proxy_stats["forwarded"], proxy_stats["received"]);
  capture1.signal(SIGTERM);
  capture2.signal(SIGTERM);
  EXPECT_EQ(capture1.wait(5000), 0);
  EXPECT_EQ(capture2.wait(5000), 0);
}

TEST(ShardProxy, ShardOfANameIsStableAndTheOptionIsChecked) {
  // FNV-1a 64 of the bytes through fmix64, mod N: fixed numbers, whatever process or host computes them.
  EXPECT_EQ(Shard::hash(""), 14695981039346656037ull);
  EXPECT_EQ(Shard::hash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Shard::bucketHash("a"), 0x82a2a958a9bece5bull);
  EXPECT_EQ(Shard::of("a", 2), 2u);
  EXPECT_EQ(Shard::of("c", 2), 1u);  // unmixed FNV-1a put every pair of names an even step apart in one shard
  // Balance: 1000 numbered names over 2 shards, and an even step in one letter not tied to one shard.
  int first = 0, same_shard = 0;
  for (int k = 0; k < 1000; ++k) first += Shard::of("walker-" + std::to_string(1000 + k).substr(1), 2) == 1;
  for (char c = 'a'; c + 2 <= 'z'; ++c)
    same_shard += Shard::of(std::string("s") + c, 2) == Shard::of(std::string("s") + static_cast<char>(c + 2), 2);
  EXPECT_EQ(first, 495);
  EXPECT_EQ(same_shard, 8);  // of 24 pairs
  EXPECT_EQ(Shard::parse("2/3").index, 2u);
  EXPECT_TRUE(Shard::parse("1/4").owns("x") == (Shard::of("x", 4) == 1));
  for (const char* bad : {"0/2", "3/2", "1", "1/0", "a/b", "1/2x", "1/2000"}) EXPECT_THROW(Shard::parse(bad), std::invalid_argument) << bad;
  ChildProcess online("online", {kBinary, "online", "--model", "m", "--frames", "5555", "--publish", "5557", "--shard", "3/2"});
  EXPECT_EQ(online.wait(10000), 2);
  EXPECT_NE(online.err().find("--shard '3/2': expected K/N with 1 <= K <= N <= 1024"), std::string::npos) << online.err();
}

TEST(Proxy, ForgetsASessionIdleForItsIntervalAndKeepsALiveOne) {
  // Two captures through one proxy with --session-idle 1: while both run, the proxy's state holds
  // both sessions (past the interval); the stopped one's state is dropped, the live one's stays.
  const std::string trc = std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc";
  const int capture_a = freePortPair(), capture_b = freePortPair(), proxy = freePortPair();
  ChildProcess stays("capture-stays", {kBinary, "capture", trc, "--session", "stays", "--loop", "--quiet", "--publish", ep(capture_a)});
  ChildProcess goes("capture-goes", {kBinary, "capture", trc, "--session", "goes", "--loop", "--quiet", "--publish", ep(capture_b)});
  ChildProcess bus("proxy", {kBinary, "proxy", "--from", ep(capture_a), ep(capture_b), "--publish", ep(proxy),
                             "--session-idle", "1"});
  ASSERT_TRUE(bus.waitForErr("proxy: from", 10000)) << bus.err();
  zmq::context_t context(1);
  auto sessionsOnProxy = [&] {
    aspace::stream::StateClient client(context);
    std::vector<aspace::stream::Envelope> entries;
    std::set<std::string> out;
    if (client.fetch(ep(proxy + 1), "", 1000, entries) == aspace::stream::SnapshotStatus::Ok)
      for (const auto& e : entries) out.insert(e.topic.session);
    return out;
  };
  auto waitFor = [&](const std::set<std::string>& want) {
    for (int k = 0; k < 150; ++k) {
      if (sessionsOnProxy() == want) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  };
  ASSERT_TRUE(waitFor({"goes", "stays"}));
  // Longer than the interval, and a sweep: live sessions are not forgotten.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  EXPECT_EQ(sessionsOnProxy(), (std::set<std::string>{"goes", "stays"}));
  ASSERT_TRUE(goes.waitForHandler(SIGTERM, 5000));
  goes.signal(SIGTERM);
  EXPECT_EQ(goes.wait(5000), 0);
  EXPECT_TRUE(waitFor({"stays"}));  // within the interval and a sweep, ~2 s
  ASSERT_TRUE(bus.waitForHandler(SIGTERM, 5000));
  bus.signal(SIGTERM);
  ASSERT_EQ(bus.wait(5000), 0);
  const auto proxy_line = lines(bus.err()).back();
  const json stats = json::parse(proxy_line.substr(proxy_line.find('{')));
  EXPECT_EQ(stats["sessions_expired"], 1);
  EXPECT_EQ(stats["sessions"], 1);
  EXPECT_EQ(stats["upstream_lost"], 0);
  stays.signal(SIGTERM);
  EXPECT_EQ(stays.wait(5000), 0);
}

}  // namespace ASPACE_TEST_FILE
