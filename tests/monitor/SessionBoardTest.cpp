// SessionBoard on the frames of a real recording (CMU 02_01, the demo's walker): overview rows,
// per-marker dropout counted exactly over its window, the stick figure from the body model's joints,
// stale and restarted streams, events numbered and bounded, and what a watched session's detail holds.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/monitor/SessionBoard.h"
#include "aspace/stream/WireCodec.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using monitor::SessionBoard;
using nlohmann::json;

namespace {

const std::string kWalk = std::string(ASPACE_DATA_DIR) + "/amc/cmu/02_01.amc";

struct Feed {
  acquisition::FileFrameSource source{acquisition::readRecording(kWalk)};
  std::uint64_t epoch = 1000;
  std::uint64_t sequence = 0;
  std::int64_t now_ns = 1'000'000'000;

  stream::Envelope info(const std::string& session) const {
    proto::SessionInfo i = source.sessionInfo(session, true);
    i.set_epoch(epoch);
    stream::WireCodec::stamp(i);
    return {{stream::TopicKind::Session, session}, i};
  }
  stream::Envelope frame(const std::string& session, int k, std::vector<int> missing = {}) {
    proto::MarkerFrame f;
    source.fill(k % source.framesPerPass(), 0, f);
    f.set_session(session);
    f.set_epoch(epoch);
    f.set_sequence(sequence++);
    f.set_capture_ns(now_ns - 2'000'000);
    for (int m : missing) {
      f.set_missing(m, true);
      for (int c = 0; c < 3; ++c) f.set_xyz(3 * m + c, NAN);
    }
    stream::WireCodec::stamp(f);
    return {{stream::TopicKind::Frames, session}, f};
  }
  static stream::Envelope phase(const std::string& session, std::uint64_t seq, double phase, std::int64_t capture_ns) {
    proto::PhaseState p;
    p.set_session(session);
    p.set_epoch(7);
    p.set_sequence(seq);
    p.set_phase(phase);
    p.set_status(proto::TRACKING_LOCKED);
    p.set_confidence(0.9);
    p.set_cadence_steps_per_min(110);
    p.set_stride(3);
    for (double a : {0.5, -0.25, 0.125}) p.add_aspace(a);
    p.mutable_latency()->set_capture_ns(capture_ns);
    stream::WireCodec::stamp(p);
    return {{stream::TopicKind::Phase, session}, p};
  }
  static stream::Envelope keyframe(const std::string& session, std::uint64_t seq, int index) {
    proto::PhaseEvent e;
    e.set_session(session);
    e.set_epoch(7);
    e.set_sequence(seq);
    e.mutable_keyframe()->set_index(static_cast<std::uint32_t>(index));
    stream::WireCodec::stamp(e);
    return {{stream::TopicKind::Events, session}, e};
  }
};

json row(const monitor::BoardSnapshot& snap, std::size_t i) { return json::parse(*snap.sessions.at(i).row); }

}  // namespace

TEST(SessionBoard, OverviewRowOfARealRecordingWithDropoutCountedOverItsWindow) {
  monitor::BoardLimits limits;
  limits.dropout_frames = 150;
  SessionBoard board(limits);
  Feed feed;
  board.apply(feed.info("walk"), feed.now_ns);
  const int markers = feed.source.resampled().markerCount();
  ASSERT_GT(markers, 20);
  // 200 frames; marker 3 missing in the last 30 of them, marker 5 in the very first 40 only (outside
  // the 150-frame window at the end).
  for (int k = 0; k < 200; ++k) {
    std::vector<int> missing;
    if (k >= 170) missing.push_back(3);
    if (k < 40) missing.push_back(5);
    board.apply(feed.frame("walk", k, missing), feed.now_ns += 33'333'333);
  }
  const auto snap = board.snapshot(feed.now_ns, {"walk"}, nullptr);
  ASSERT_EQ(snap->sessions.size(), 1u);
  const json r = row(*snap, 0);
  EXPECT_EQ(r["session"], "walk");
  EXPECT_EQ(r["status"], "no-phase");  // no online stage yet
  EXPECT_EQ(r["markers"], markers);
  EXPECT_EQ(r["missing"], 1);
  EXPECT_EQ(r["frames"], 200);
  EXPECT_EQ(r["marker_set"], "cmu-asf");
  EXPECT_TRUE(r["phase"].is_null());
  EXPECT_NE(std::find(r["problems"].begin(), r["problems"].end(), "markers"), r["problems"].end());

  const json d = json::parse(*snap->sessions[0].detail);
  ASSERT_EQ(d["dropout"].size(), static_cast<std::size_t>(markers));
  EXPECT_DOUBLE_EQ(d["dropout"][3].get<double>(), 0.2);  // 30 of 150
  EXPECT_DOUBLE_EQ(d["dropout"][5].get<double>(), 0.0);  // left the window
  EXPECT_DOUBLE_EQ(d["dropout_window_s"].get<double>(), 5.0);
  // The stick figure: every joint of the body model from the CMU skeleton, the missing marker
  // marked and drawn where it was last seen, a standing person (head above the pelvis, feet below).
  const json& fig = d["figure"];
  ASSERT_EQ(fig["joints"].size(), 15u);
  for (const auto& j : fig["joints"]) EXPECT_TRUE(j.is_array());
  EXPECT_EQ(fig["missing"], json::array({3}));
  EXPECT_TRUE(fig["markers"][3].is_array());
  EXPECT_GT(fig["joints"][14][1].get<double>(), 0.4);   // head, metres above the pelvis
  EXPECT_LT(fig["joints"][5][1].get<double>(), -0.6);   // left ankle below
  EXPECT_EQ(fig["up"], "y");
}

TEST(SessionBoard, PhaseLagAndTrailAndStaleMessages) {
  SessionBoard board;
  Feed feed;
  board.apply(feed.info("s"), feed.now_ns);
  // Lags of 1..100 ms: p50 and p99 are the 51st and 100th smallest.
  for (int k = 1; k <= 100; ++k) board.apply(Feed::phase("s", k, k / 100.0, feed.now_ns - k * 1'000'000), feed.now_ns);
  board.apply(Feed::phase("s", 50, 0.5, feed.now_ns), feed.now_ns);  // old sequence: stale, ignored
  EXPECT_EQ(board.counters().stale, 1u);
  const auto snap = board.snapshot(feed.now_ns, {"s"}, nullptr);
  const json r = row(*snap, 0);
  EXPECT_EQ(r["status"], "locked");
  EXPECT_DOUBLE_EQ(r["phase"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(r["lag_p50_ms"].get<double>(), 51.0);
  EXPECT_DOUBLE_EQ(r["lag_p99_ms"].get<double>(), 100.0);
  ASSERT_EQ(snap->sessions[0].trail->size(), 100u);
  EXPECT_EQ(snap->sessions[0].trail->back().seq, 100u);
  EXPECT_FLOAT_EQ(snap->sessions[0].trail->back().a[1], -0.25f);
  // A gap of 9 phase messages is counted as lost by our subscription.
  board.apply(Feed::phase("s", 110, 0.1, feed.now_ns), feed.now_ns);
  EXPECT_EQ(board.counters().gaps, 1u);
  EXPECT_EQ(board.counters().lost, 9u);
}

TEST(SessionBoard, CaptureRestartStartsANewGenerationAndRowsWaitForTheirInterval) {
  monitor::BoardLimits limits;
  limits.overview_interval_s = 0.25;
  SessionBoard board(limits);
  Feed feed;
  board.apply(feed.info("s"), feed.now_ns);
  for (int k = 0; k < 10; ++k) board.apply(feed.frame("s", k), feed.now_ns);
  auto a = board.snapshot(feed.now_ns, {}, nullptr);
  EXPECT_EQ(a->sessions[0].generation, 1u);
  EXPECT_FALSE(a->sessions[0].watched);
  EXPECT_FALSE(a->sessions[0].detail);
  const auto version = a->sessions[0].row_version;
  // New data 100 ms later: the row is not rebuilt before its interval; 300 ms later it is.
  board.apply(feed.frame("s", 10), feed.now_ns + 100'000'000);
  EXPECT_EQ(board.snapshot(feed.now_ns + 100'000'000, {}, nullptr)->sessions[0].row_version, version);
  EXPECT_EQ(board.snapshot(feed.now_ns + 300'000'000, {}, nullptr)->sessions[0].row_version, version + 1);
  // The capture restarts (new epoch, sequence from 0): a new generation, counted.
  feed.epoch = 2000;
  feed.sequence = 0;
  board.apply(feed.frame("s", 0), feed.now_ns + 400'000'000);
  const auto b = board.snapshot(feed.now_ns + 700'000'000, {}, nullptr);
  EXPECT_EQ(b->sessions[0].generation, 2u);
  EXPECT_EQ(board.counters().restarts, 1u);
  EXPECT_EQ(row(*b, 0)["frames"], 1);
  // Silence: no message for more than silent_after_s shows as silent, a problem.
  const auto c = board.snapshot(feed.now_ns + 3'500'000'000, {}, nullptr);
  EXPECT_EQ(row(*c, 0)["status"], "silent");
}

TEST(SessionBoard, EventsAreNumberedPerSessionOrderedAcrossSessionsAndBounded) {
  monitor::BoardLimits limits;
  limits.events = 8;
  SessionBoard board(limits);
  for (int k = 0; k < 20; ++k) {
    board.apply(Feed::keyframe("a", k, k % 6), 1);
    board.apply(Feed::keyframe("b", k, k % 6), 1);
  }
  const auto snap = board.snapshot(1, {"a", "b"}, nullptr);
  ASSERT_EQ(snap->sessions.size(), 2u);
  const auto& a = *snap->sessions[0].events;
  const auto& b = *snap->sessions[1].events;
  ASSERT_EQ(a.size(), 8u);
  EXPECT_EQ(a.front().number, 13u);
  EXPECT_EQ(a.back().number, 20u);
  EXPECT_LT(a.back().seq, b.back().seq);  // b's 20th arrived after a's 20th
  const json last = json::parse(*a.back().json);
  EXPECT_EQ(last["type"], "keyframe");
  EXPECT_EQ(last["keyframe"], 19 % 6);
  EXPECT_EQ(board.counters().events, 40u);
}

TEST(SessionBoard, FootEventsAreShownWithFootKindAndTheirOwnTime) {
  SessionBoard board(monitor::BoardLimits{});
  const auto foot = [](std::uint64_t seq, proto::Foot side, proto::FootEventKind kind, double t) {
    proto::PhaseEvent e;
    e.set_session("a");
    e.set_epoch(7);
    e.set_sequence(seq);
    e.set_time_s(t + 0.05);  // reported a little after it happened
    e.mutable_foot()->set_foot(side);
    e.mutable_foot()->set_kind(kind);
    e.mutable_foot()->set_time_s(t);
    stream::WireCodec::stamp(e);
    return stream::Envelope{{stream::TopicKind::Events, "a"}, e};
  };
  board.apply(foot(0, proto::FOOT_RIGHT, proto::FOOT_STRIKE, 1.25), 1);
  board.apply(foot(1, proto::FOOT_LEFT, proto::FOOT_OFF, 1.5), 1);
  board.apply(foot(2, proto::FOOT_UNSPECIFIED, proto::FOOT_EVENT_UNSPECIFIED, 1.75), 1);
  const auto snap = board.snapshot(1, {"a"}, nullptr);
  const auto& events = *snap->sessions.at(0).events;
  ASSERT_EQ(events.size(), 3u);
  const json strike = json::parse(*events[0].json), off = json::parse(*events[1].json), odd = json::parse(*events[2].json);
  EXPECT_EQ(strike["type"], "foot");
  EXPECT_EQ(strike["foot"], "right");
  EXPECT_EQ(strike["kind"], "strike");
  EXPECT_DOUBLE_EQ(strike["foot_time_s"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(strike["time_s"].get<double>(), 1.3);
  EXPECT_EQ(off["foot"], "left");
  EXPECT_EQ(off["kind"], "off");
  EXPECT_EQ(odd["foot"], "unknown");
  EXPECT_EQ(odd["kind"], "unknown");
}

TEST(SessionBoard, ForgedSequenceNumbersAreNotShownAndSessionsAreCapped) {
  // A phase message with sequence 2^64 - 2 (issue 14's forged number) must neither show on the
  // board nor make the genuine messages after it stale.
  monitor::BoardLimits limits;
  limits.max_sessions = 3;
  SessionBoard board(limits);
  Feed feed;
  board.apply(feed.info("s"), feed.now_ns);
  for (int k = 1; k <= 10; ++k) board.apply(Feed::phase("s", k, k / 100.0, feed.now_ns), feed.now_ns);
  board.apply(Feed::phase("s", ~0ull - 1, 0.99, feed.now_ns), feed.now_ns);
  for (int k = 11; k <= 20; ++k) board.apply(Feed::phase("s", k, k / 100.0, feed.now_ns), feed.now_ns);
  EXPECT_EQ(board.counters().suspect, 1u);
  EXPECT_EQ(board.counters().stale, 0u);
  EXPECT_EQ(board.counters().lost, 0u);
  const auto snap = board.snapshot(feed.now_ns, {"s"}, nullptr);
  EXPECT_DOUBLE_EQ(row(*snap, 0)["phase"].get<double>(), 0.2);
  EXPECT_EQ(snap->sessions[0].trail->back().seq, 20u);
  // Sessions beyond the cap are refused (counted), those on the board still update.
  for (int i = 0; i < 10; ++i) board.apply(feed.info("n" + std::to_string(i)), feed.now_ns);
  EXPECT_EQ(board.size(), 3u);
  EXPECT_EQ(board.counters().sessions_refused, 8u);
  board.apply(Feed::phase("s", 21, 0.21, feed.now_ns), feed.now_ns);
  EXPECT_EQ(board.counters().sessions_refused, 8u);
}
}  // namespace ASPACE_TEST_FILE
