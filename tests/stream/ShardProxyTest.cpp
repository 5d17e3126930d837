// Two sharded online stages behind one `aspace proxy`, fed by two captures of 20 sessions each,
// all real processes over loopback (issue 20): every session is tracked by exactly one stage, the
// one its name hashes to; no session is lost or tracked twice; each stage's input is its own
// sessions' frames only (the proxy's XPUB routes by the stage's per-session subscriptions); a
// restarted stage takes its sessions again. And the proxy's state endpoint holds every upstream's.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "ChildProcess.h"
#include "OnlineFixture.h"
#include "aspace/stream/Shard.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::stream::Shard;
using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using aspace::test::lines;
using nlohmann::json;

namespace {
const std::string kBinary = ASPACE_BINARY;
const std::string kWalk = std::string(ASPACE_DATA_DIR) + "/amc/cmu/35_01.amc";
constexpr int kSessionsPerCapture = 20;

std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }
// Equal lengths, so no name is a prefix of another (ZeroMQ matches prefixes).
std::string sessionName(int k) { return std::string("walker-") + (k < 10 ? "0" : "") + std::to_string(k); }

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
}  // namespace

TEST(ShardProxy, TwoStagesBehindOneProxyTrackEverySessionExactlyOnce) {
  const std::string& model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  const int capture_a = freePortPair(), capture_b = freePortPair(), proxy = freePortPair();
  ChildProcess capture1("capture-a", captureArgs(capture_a, 0));
  ChildProcess capture2("capture-b", captureArgs(capture_b, kSessionsPerCapture));
  ChildProcess bus("proxy", {kBinary, "proxy", "--from", ep(capture_a), ep(capture_b), "--publish", ep(proxy)});
  ASSERT_TRUE(bus.waitForErr("proxy: from", 10000)) << bus.err();
  auto stage = [&](int k, const std::string& seconds) {
    return std::make_unique<ChildProcess>("stage" + std::to_string(k),
                                          std::vector<std::string>{kBinary, "online", "--model", model, "--frames", ep(proxy),
                                                                   "--publish", ep(freePortPair()), "--shard",
                                                                   std::to_string(k) + "/2", "--seconds", seconds});
  };
  // Stage 1 runs twice (a restart), stage 2 throughout.
  auto stage1 = stage(1, "3");
  auto stage2 = stage(2, "6.5");
  ASSERT_EQ(stage1->wait(20000), 0) << stage1->err();
  const StageRun first = stageRun(*stage1);
  auto stage1_again = stage(1, "3");
  ASSERT_EQ(stage1_again->wait(20000), 0) << stage1_again->err();
  ASSERT_EQ(stage2->wait(20000), 0) << stage2->err();
  const StageRun again = stageRun(*stage1_again), second = stageRun(*stage2);

  std::map<int, std::set<std::string>> expected;
  for (int k = 0; k < 2 * kSessionsPerCapture; ++k) expected[Shard::of(sessionName(k), 2)].insert(sessionName(k));
  ASSERT_FALSE(expected[1].empty());
  ASSERT_FALSE(expected[2].empty());
  EXPECT_EQ(first.sessions, expected[1]);
  EXPECT_EQ(again.sessions, expected[1]);  // after the restart, every one of them again
  EXPECT_EQ(second.sessions, expected[2]);
  for (const StageRun* run : {&first, &again, &second}) {
    ASSERT_TRUE(run->stats.is_object());
    EXPECT_EQ(run->stats["sessions"], run->sessions.size());  // none created beyond its shard
    EXPECT_EQ(run->stats["frames_other_shard"], 0);  // the proxy sent it only its own sessions' frames
    EXPECT_EQ(run->stats["frames_received"], run->stats["frames_processed"]);
    EXPECT_EQ(run->stats["frames_lost"], 0);
    EXPECT_GT(run->stats["infos_other_shard"], 0);  // it saw the others' SessionInfos, and ignored them
  }
  // The proxy's state endpoint answers with the sessions of both captures.
  ChildProcess listen("listen", {kBinary, "listen", ep(proxy), "--json", "--count", "100000", "--timeout", "1"});
  ASSERT_EQ(listen.wait(10000), 3) << listen.err();  // --count not reached: it printed the snapshot and 1 s of live
  const auto stats = json::parse(lines(listen.err()).back().substr(lines(listen.err()).back().find('{')));
  EXPECT_EQ(stats["snapshot"], "ok");
  EXPECT_GE(stats["snapshot_entries"], 2 * 2 * kSessionsPerCapture);  // session/ and frames/ of each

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
  // FNV-1a 64 of the bytes, mod N: fixed numbers, whatever process or host computes them.
  EXPECT_EQ(Shard::hash(""), 14695981039346656037ull);
  EXPECT_EQ(Shard::hash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Shard::of("a", 2), static_cast<unsigned>(0xaf63dc4c8601ec8cull % 2) + 1);
  EXPECT_EQ(Shard::parse("2/3").index, 2u);
  EXPECT_TRUE(Shard::parse("1/4").owns("x") == (Shard::of("x", 4) == 1));
  for (const char* bad : {"0/2", "3/2", "1", "1/0", "a/b", "1/2x", "1/2000"}) EXPECT_THROW(Shard::parse(bad), std::invalid_argument) << bad;
  ChildProcess online("online", {kBinary, "online", "--model", "m", "--frames", "5555", "--publish", "5557", "--shard", "3/2"});
  EXPECT_EQ(online.wait(10000), 2);
  EXPECT_NE(online.err().find("--shard '3/2': expected K/N with 1 <= K <= N <= 1024"), std::string::npos) << online.err();
}

}  // namespace ASPACE_TEST_FILE
