// `aspace replay` into a second `aspace record`: same frames (contents, frame numbers, sequence
// numbers) at --max and paced, the schedule kept at a speed factor, seeks, loop, pause.
#include <gtest/gtest.h>

#include <algorithm>

#include <map>

#include "ReplayTestSupport.h"
#include "aspace/replay/SessionFile.h"
#include "aspace/replay/SessionReplayer.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/StateClient.h"

namespace aspace::replay {
namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)
namespace {

using testing::Child;
using testing::ScratchDir;
using testing::dataFile;

std::map<std::string, std::vector<std::pair<std::int64_t, proto::MarkerFrame>>> framesOf(const std::string& path) {
  SessionFile f(path);
  std::map<std::string, std::vector<std::pair<std::int64_t, proto::MarkerFrame>>> out;
  stream::WireCodec codec;
  stream::Envelope env;
  f.forEach([&](const RecordView& r) {
    std::string_view topic, payload;
    if (r.type == RecordType::Message && SessionFile::splitMessage(r.body, topic, payload) &&
        codec.decode(topic, payload, env) == stream::DecodeStatus::Ok)
      if (auto* m = std::get_if<proto::MarkerFrame>(&env.message)) out[m->session()].emplace_back(r.receive_ns, *m);
    return true;
  });
  return out;
}

// Same recorded content: frame, pass, sequence, time, source frame, coordinates, flags.
bool sameContent(const proto::MarkerFrame& a, const proto::MarkerFrame& b, std::uint64_t sequence_offset = 0) {
  if (a.frame() != b.frame() || a.sequence() + sequence_offset != b.sequence() || a.time_s() != b.time_s() ||
      a.source_frame() != b.source_frame() || a.xyz_size() != b.xyz_size())
    return false;
  return std::memcmp(a.xyz().data(), b.xyz().data(), sizeof(float) * a.xyz_size()) == 0 &&
         std::equal(a.missing().begin(), a.missing().end(), b.missing().begin()) &&
         std::equal(a.residual().begin(), a.residual().end(), b.residual().begin());
}

class Replay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("replay");
    // A paced (real-time) recording of Walk (76 frames, 2.5 s) and a --max one of Gait + Walk.
    paced_ = record("paced", {"capture", dataFile("trc/opensim/subject01_walk1.trc"), "--session", "walk"}, false);
    fast_ = record("fast", {"capture", dataFile("trc/btk/Gait.trc"), dataFile("trc/opensim/subject01_walk1.trc"),
                            "--session", "gait", "--session", "walk"}, true);
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::string record(const std::string& name, std::vector<std::string> capture, bool max) {
    const std::string ep = dir_->endpoint(name), out = dir_->file(name + ".asr");
    Child recorder({"record", "--from", ep, "--out", out, "--flush-interval", "0.2", "--quiet"}, dir_->file(name + "_r.log"));
    testing::waitForFile(out, 32);
    for (auto a : {"--publish", ep.c_str(), "--no-state", "--wait-subscriber", "10", "--quiet"}) capture.push_back(a);
    if (max) capture.push_back("--max");
    EXPECT_EQ(testing::runAspace(capture, dir_->file(name + "_c.log")), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    recorder.signal(SIGINT);
    EXPECT_EQ(recorder.wait(10), 0);
    return out;
  }

  // Replays `file` with extra args into a fresh recorder; returns the re-recording.
  static std::string rerecord(const std::string& name, const std::string& file, std::vector<std::string> args,
                              double stop_after_s = 0, std::string* log = nullptr) {
    const std::string ep = dir_->endpoint(name), out = dir_->file(name + ".asr");
    Child recorder({"record", "--from", ep, "--out", out, "--flush-interval", "0.2", "--quiet"}, dir_->file(name + "_r.log"));
    testing::waitForFile(out, 32);
    std::vector<std::string> replay = {"replay", file, "--publish", ep, "--wait-subscriber", "10"};
    replay.insert(replay.end(), args.begin(), args.end());
    Child replayer(replay, dir_->file(name + "_p.log"));
    if (stop_after_s > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(stop_after_s));
      replayer.signal(SIGINT);
    }
    EXPECT_EQ(replayer.wait(30), 0) << replayer.output();
    if (log) *log = replayer.output();
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    recorder.signal(SIGINT);
    EXPECT_EQ(recorder.wait(10), 0);
    return out;
  }

  static ScratchDir* dir_;
  static std::string paced_, fast_;
};
ScratchDir* Replay::dir_ = nullptr;
std::string Replay::paced_, Replay::fast_;

TEST_F(Replay, MaxReproducesEveryFrameOfEverySession) {
  const auto original = framesOf(fast_);
  const auto again = framesOf(rerecord("max", fast_, {"--max"}));
  ASSERT_EQ(original.size(), 2u);
  for (const auto& [session, frames] : original) {
    ASSERT_EQ(again.at(session).size(), frames.size()) << session;
    for (std::size_t i = 0; i < frames.size(); ++i)
      ASSERT_TRUE(sameContent(frames[i].second, again.at(session)[i].second)) << session << " frame " << i;
    EXPECT_NE(frames[0].second.epoch(), again.at(session)[0].second.epoch());  // a replay is its own run
  }
}

TEST_F(Replay, PacedReplayKeepsTheRecordedScheduleAtSpeedOneAndTwo) {
  const auto original = framesOf(paced_).at("walk");
  ASSERT_EQ(original.size(), 76u);
  const double span = (original.back().first - original.front().first) * 1e-9;
  EXPECT_NEAR(span, 75 / 30.0, 0.01);  // capture's absolute schedule, as received
  for (double speed : {1.0, 2.0}) {
    const auto again = framesOf(rerecord("speed" + std::to_string(int(speed)), paced_, {"--speed", std::to_string(speed)})).at("walk");
    ASSERT_EQ(again.size(), 76u);
    // Each frame released at its recorded offset / speed. The machine is shared (2 cores, many
    // builds): single frames may be a scheduling quantum late, the schedule as a whole may not.
    // Errors are taken against the median offset, so one late anchor frame does not shift them all.
    std::vector<double> offset(again.size());
    for (std::size_t i = 0; i < again.size(); ++i) {
      ASSERT_TRUE(sameContent(original[i].second, again[i].second)) << i;
      const double want = (original[i].first - original[0].first) * 1e-9 / speed;
      const double got = (again[i].first - again[0].first) * 1e-9;
      offset[i] = got - want;
    }
    std::vector<double> sorted = offset;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    double sum_error = 0, max_error = 0;
    int late = 0;  // frames more than 60 ms off: a descheduled recorder (seen: one at 109 ms, load 10)
    for (std::size_t i = 0; i < offset.size(); ++i) {
      const double e = std::abs(offset[i] - median);
      sum_error += e;
      max_error = std::max(max_error, e);
      late += e >= 0.060;
      ASSERT_LT(e, 0.250) << "speed " << speed << " frame " << i;
    }
    EXPECT_LE(late, 3) << "speed " << speed << ": frames released more than 60 ms off their schedule";
    EXPECT_LT(std::abs(median), 0.060) << "speed " << speed;
    EXPECT_LT(sum_error / again.size(), 0.005) << "speed " << speed;
    std::cerr << "replay --speed " << speed << ": mean |release error| " << sum_error / again.size() * 1e3
              << " ms, max " << max_error * 1e3 << " ms over 76 frames\n";
  }
}

TEST_F(Replay, SeekByFrameTimeAndStrideWindowAndSessionFilter) {
  auto a = framesOf(rerecord("seekframe", fast_, {"--max", "--start-frame", "40", "--sessions", "gait"}));
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(a.at("gait").size(), 146u - 40u);
  EXPECT_EQ(a.at("gait").front().second.frame(), 40u);
  EXPECT_EQ(a.at("gait").front().second.sequence(), 40u);  // recorded sequence kept
  // Paced recording: --start 1 --duration 0.5 selects the frames received in [1.0, 1.5) s.
  const auto original = framesOf(paced_).at("walk");
  std::size_t expected = 0;
  for (const auto& [t, f] : original) {
    const double s = (t - original[0].first) * 1e-9;
    expected += s >= 1.0 && s < 1.5;
  }
  auto b = framesOf(rerecord("seektime", paced_, {"--max", "--start", "1", "--duration", "0.5"}));
  EXPECT_EQ(b.at("walk").size(), expected);
  EXPECT_NEAR(static_cast<double>(expected), 15.0, 1.0);  // 0.5 s at 30 Hz, as the recording's receive jitter falls
  std::string log;
  EXPECT_EQ(testing::runAspace({"replay", paced_, "--publish", dir_->endpoint("bad"), "--start-stride", "2"},
                               dir_->file("stride.log"), &log), 1);
  EXPECT_NE(log.find("stride 2 was not recorded"), std::string::npos) << log;
  EXPECT_EQ(testing::runAspace({"replay", paced_, "--publish", dir_->endpoint("bad"), "--sessions", "nope"},
                               dir_->file("nope.log"), &log), 1);
  EXPECT_NE(log.find("no frames of session 'nope' recorded (sessions: walk)"), std::string::npos) << log;
}

TEST_F(Replay, LoopRenumbersPassesSoSequencesKeepIncreasing) {
  const auto original = framesOf(paced_).at("walk");
  std::size_t per_pass = 0;  // frames received in the first 0.5 s of the recording (about 15)
  while ((original[per_pass].first - original[0].first) * 1e-9 < 0.5) ++per_pass;
  const auto again = framesOf(rerecord("loop", paced_, {"--loop", "--speed", "10", "--duration", "0.5"}, 1.0)).at("walk");
  // At 10x a pass lasts about 50 ms; one second gives many passes.
  ASSERT_GE(again.size(), 3 * per_pass);
  SessionFile f(dir_->file("loop.asr"));
  EXPECT_EQ(f.statistics().sessions().at("walk").gaps, 0u);
  EXPECT_EQ(f.statistics().sessions().at("walk").stale, 0u);
  for (std::size_t i = 1; i < again.size(); ++i) ASSERT_EQ(again[i].second.sequence(), again[i - 1].second.sequence() + 1);
  EXPECT_EQ(again[per_pass].second.frame(), again[0].second.frame());
  EXPECT_EQ(again[per_pass].second.pass(), 1u);
  EXPECT_EQ(again[per_pass - 1].second.pass(), 0u);
}

// Late joiners: like `aspace capture`, the replayer serves the last SessionInfo and frame.
TEST_F(Replay, StateEndpointServesTheLatestSessionInfoAndFrame) {
  const std::string ep = dir_->endpoint("statepub"), state = dir_->endpoint("state");
  Child replayer({"replay", paced_, "--publish", ep, "--state", state}, dir_->file("state_p.log"));
  zmq::context_t context(1);
  stream::StateClient client(context);
  // Latest, not first: two snapshots 0.7 s apart (counted from the first answer, so a slow process
  // start does not matter) must show the replay ~21 frames further on at 30 Hz.
  auto latest = [&](proto::SessionInfo& info, proto::MarkerFrame& frame) {
    std::vector<stream::Envelope> snapshot;
    ASSERT_EQ(client.fetch(state, "walk", 5000, snapshot), stream::SnapshotStatus::Ok) << client.lastError();
    bool has_info = false, has_frame = false;
    for (const auto& e : snapshot) {
      if (auto* i = std::get_if<proto::SessionInfo>(&e.message)) info = *i, has_info = true;
      if (auto* f = std::get_if<proto::MarkerFrame>(&e.message)) frame = *f, has_frame = true;
    }
    ASSERT_TRUE(has_info);
    ASSERT_TRUE(has_frame);
  };
  proto::SessionInfo first_info, info_storage;
  proto::MarkerFrame first_frame, frame_storage;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_NO_FATAL_FAILURE(latest(first_info, first_frame));
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ASSERT_NO_FATAL_FAILURE(latest(info_storage, frame_storage));
  replayer.signal(SIGINT);
  EXPECT_EQ(replayer.wait(10), 0);
  const proto::SessionInfo* info = &info_storage;
  const proto::MarkerFrame* frame = &frame_storage;
  EXPECT_EQ(info->session(), "walk");
  EXPECT_EQ(frame->epoch(), info->epoch());
  EXPECT_GT(frame->frame(), first_frame.frame() + 5) << "the state endpoint kept an old frame";
  EXPECT_LT(frame->frame(), first_frame.frame() + 40);
  const auto original = framesOf(paced_).at("walk");
  EXPECT_TRUE(sameContent(original[frame->sequence()].second, *frame));
}

TEST_F(Replay, PausedStartsOnlyOnSigusr1) {
  const std::string ep = dir_->endpoint("paused"), out = dir_->file("paused.asr");
  Child recorder({"record", "--from", ep, "--out", out, "--flush-interval", "0.1", "--quiet"}, dir_->file("paused_r.log"));
  testing::waitForFile(out, 32);
  Child replayer({"replay", fast_, "--publish", ep, "--max", "--paused", "--wait-subscriber", "10"}, dir_->file("paused_p.log"));
  ASSERT_TRUE(replayer.waitForHandler(SIGUSR1, 10000));  // SIGUSR1's default action would end it
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const std::int64_t resumed = stream::MonotonicClock::nowNs();
  replayer.signal(SIGUSR1);
  EXPECT_EQ(replayer.wait(20), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  recorder.signal(SIGINT);
  EXPECT_EQ(recorder.wait(10), 0);
  const auto frames = framesOf(out);
  ASSERT_EQ(frames.at("gait").size(), 146u);
  EXPECT_GE(frames.at("gait").front().first, resumed);  // nothing went out while paused
}

}  // namespace
}  // namespace ASPACE_TEST_FILE
}  // namespace aspace::replay
