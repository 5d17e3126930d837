// A subscriber of the online stage's publish endpoint that never reads must not slow the stage or
// the other subscribers; what it misses (dropped at ZeroMQ's high-water mark, invisible to the
// sender) is counted on its side as PhaseState sequence gaps. Real TCP loopback, the real stage
// (in this process, its own ZeroMQ context) tracking CMU 35_01 frames for 30 sessions with the
// model of subject 07. No timing threshold tighter than a minute.
#include <gtest/gtest.h>

#include <zmq.hpp>

#include "OnlineFixture.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/model/ModelFile.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/OnlineStage.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/Subscriber.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::stream;
using aspace::analysis::OnlineModel;

TEST(OnlineStage, SlowSubscriberDoesNotSlowTheStageAndSeesItsDropsAsCountedGaps) {
  const std::string model_path = test::subject07Model();
  ASSERT_FALSE(model_path.empty());
  const auto model = OnlineModel::fromActionModel(model::ModelFile::load(model_path));
  const acquisition::FileFrameSource walk(acquisition::readRecording(test::kCmu + "35_01.amc"), 30.0);
  constexpr int kSessions = 30;
  constexpr int kTicks = 2000;  // 60000 PhaseStates (~11 MB): beyond the slow reader's HWM and socket buffers

  zmq::context_t stage_context(1), context(1);
  Publisher capture(context, "tcp://127.0.0.1:0", PublisherOptions{100000, 0});
  OnlineStageOptions options = test::loopbackStageOptions(capture.endpoint());
  options.hwm = 1000;
  OnlineStage stage(stage_context, model, options);

  // The slow one: a raw SUB with a tiny queue and socket buffer, never read until the end.
  zmq::socket_t slow(context, zmq::socket_type::sub);
  slow.set(zmq::sockopt::rcvhwm, 10);
  slow.set(zmq::sockopt::rcvbuf, 4096);
  slow.set(zmq::sockopt::linger, 0);
  slow.set(zmq::sockopt::subscribe, "phase/");
  slow.connect(stage.publishEndpoint());
  Subscriber fast(context, SubscriberOptions{1000000});
  fast.subscribe("phase/");
  fast.connect(stage.publishEndpoint());

  std::vector<std::string> names;
  for (int s = 0; s < kSessions; ++s) names.push_back("walker" + std::to_string(s));
  const auto deadline = MonotonicClock::nowNs() + 60'000'000'000;
  while ((stage.publisherCounters().subscriptions < 2 || stage.counters().sessions < kSessions) &&
         MonotonicClock::nowNs() < deadline) {
    for (const auto& name : names) {
      auto info = walk.sessionInfo(name, true);
      info.set_epoch(5);
      capture.publish(info);
    }
    stage.poll(20);
  }
  ASSERT_EQ(stage.publisherCounters().subscriptions, 2u);
  ASSERT_EQ(stage.counters().sessions, std::uint64_t(kSessions));

  SequenceTracker fast_sequences;
  Envelope envelope;
  std::uint64_t fast_received = 0, bad_latency = 0;
  auto drainFast = [&] {
    while (fast.receive(envelope, 0) == ReceiveStatus::Message) {
      const auto& p = std::get<proto::PhaseState>(envelope.message);
      fast_sequences.observe(p.session(), p.epoch(), p.sequence());
      const auto& l = p.latency();
      // Outputs leave in bursts, but each is stamped when handed to the socket.
      if (!(l.received_ns() > 0 && l.computed_ns() >= l.received_ns() && l.published_ns() >= l.computed_ns())) ++bad_latency;
      ++fast_received;
    }
  };
  proto::MarkerFrame frame;
  std::uint64_t sent = 0;
  const auto t0 = MonotonicClock::nowNs();
  for (int k = 0; k < kTicks && MonotonicClock::nowNs() < deadline; ++k) {
    for (const auto& name : names) {
      walk.fill(k % walk.framesPerPass(), static_cast<std::uint32_t>(k / walk.framesPerPass()), frame);
      frame.set_session(name);
      frame.set_epoch(5);
      frame.set_sequence(static_cast<std::uint64_t>(k));
      ASSERT_TRUE(capture.publish(frame));
      ++sent;
    }
    // One tick's frames in, processed, out; the stage never waits for the slow reader.
    while (stage.counters().frames_processed < sent && MonotonicClock::nowNs() < deadline) stage.poll(10);
    drainFast();
  }
  const double run_s = (MonotonicClock::nowNs() - t0) / 1e9;
  ASSERT_EQ(sent, std::uint64_t(kSessions) * kTicks) << "timed out after " << run_s << " s";
  for (int i = 0; i < 200 && fast_received < sent; ++i) {
    stage.poll(5);
    drainFast();
  }

  // The stage: every frame processed and published, nothing refused by ZeroMQ.
  EXPECT_EQ(stage.counters().frames_processed, sent);
  EXPECT_EQ(stage.counters().frames_lost, 0u);
  EXPECT_EQ(stage.counters().phase_published, sent);
  EXPECT_EQ(stage.publisherCounters().send_failures, 0u);
  // The subscriber that keeps up: everything, in order, nothing lost.
  EXPECT_EQ(fast_received, sent);
  EXPECT_EQ(fast_sequences.total().lost, 0u);
  EXPECT_EQ(fast_sequences.total().gaps, 0u);
  EXPECT_EQ(fast_sequences.streams().size(), std::size_t(kSessions));
  EXPECT_EQ(bad_latency, 0u);

  // The slow one now reads its backlog (the oldest messages: what ZeroMQ dropped is everything
  // after it), then one more tick goes out: its drops show up as one gap per session.
  SequenceTracker slow_sequences;
  std::uint64_t slow_received = 0;
  proto::PhaseState state;
  zmq::message_t topic, payload;
  auto readSlow = [&](int quiet_ms) {
    zmq::pollitem_t item{slow.handle(), 0, ZMQ_POLLIN, 0};
    while (zmq::poll(&item, 1, std::chrono::milliseconds(quiet_ms)) > 0) {
      while (slow.recv(topic, zmq::recv_flags::dontwait)) {
        ASSERT_TRUE(topic.more());
        ASSERT_TRUE(slow.recv(payload, zmq::recv_flags::none));
        ASSERT_TRUE(state.ParseFromArray(payload.data(), static_cast<int>(payload.size())));
        slow_sequences.observe(state.session(), state.epoch(), state.sequence());
        ++slow_received;
      }
    }
  };
  readSlow(500);
  const std::uint64_t backlog = slow_received;
  EXPECT_GT(backlog, 0u);
  EXPECT_LT(backlog, sent);
  for (const auto& name : names) {
    walk.fill(kTicks % walk.framesPerPass(), static_cast<std::uint32_t>(kTicks / walk.framesPerPass()), frame);
    frame.set_session(name);
    frame.set_epoch(5);
    frame.set_sequence(static_cast<std::uint64_t>(kTicks));
    ASSERT_TRUE(capture.publish(frame));
    ++sent;
  }
  // Under this load the stage may hold outputs up to hold_us: poll until they are out too.
  while ((stage.counters().frames_processed < sent || stage.counters().phase_published < sent) &&
         MonotonicClock::nowNs() < deadline)
    stage.poll(10);
  EXPECT_EQ(stage.counters().phase_published, sent);
  readSlow(1000);
  const SequenceStats total = slow_sequences.total();
  EXPECT_EQ(slow_received, backlog + kSessions);
  // At least one gap a session. More when the machine is loaded: the slow socket's I/O thread keeps
  // moving what the kernel buffered into its pipe, so ZeroMQ may accept a few messages between two
  // runs of drops (seen: two gaps a session at load 8). Each lost message is counted either way.
  EXPECT_GE(total.gaps, std::uint64_t(kSessions));
  EXPECT_LE(total.gaps, std::uint64_t(kSessions) * 4);
  EXPECT_EQ(slow_received + total.lost, sent);
  ASSERT_EQ(slow_sequences.streams().size(), std::size_t(kSessions));
  for (const auto& [session, s] : slow_sequences.streams()) {
    // Sequences 0..kTicks of each session: each one received or counted lost.
    EXPECT_EQ(s.first_sequence, 0u) << session;
    EXPECT_EQ(s.last_sequence, std::uint64_t(kTicks)) << session;
    EXPECT_EQ(s.received + s.lost, std::uint64_t(kTicks) + 1) << session;
  }
  RecordProperty("slow_received", static_cast<int>(slow_received));
  RecordProperty("slow_lost", static_cast<int>(total.lost));
  std::printf("stage: %llu frames in %.2f s; slow subscriber received %llu, lost %llu in %llu gaps\n",
              static_cast<unsigned long long>(sent), run_s, static_cast<unsigned long long>(slow_received),
              static_cast<unsigned long long>(total.lost), static_cast<unsigned long long>(total.gaps));
}
}  // namespace ASPACE_TEST_FILE
