// OnlineStageOptions::hold_us: under heavy load a burst's outputs may wait for the next bursts' and
// go out together, never longer than the hold (plus the poll's 1 ms resolution), never below the
// heavy-load rate, and never lost: the last outputs leave by their deadline even when the input
// stops. Real TCP loopback, the real stage in this process tracking CMU 35_01 with the model of
// subject 07. The hold is 40 ms here (1 ms in production) so it stands clear of scheduling noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <zmq.hpp>

#include "OnlineFixture.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/model/ModelFile.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/OnlineStage.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/Subscriber.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::stream;
using aspace::analysis::OnlineModel;

namespace {
struct HoldRun {
  std::uint64_t sent = 0, received = 0, published = 0;
  std::vector<double> held_ms;  // published_ns − received_ns of each PhaseState, after the first 0.2 s
  double last_arrival_after_input_ms = -1;  // when the last PhaseState arrived, after the last frame was sent
};

HoldRun run(double heavy_above_hz) {
  const auto model = OnlineModel::fromActionModel(model::ModelFile::load(test::subject07Model()));
  const acquisition::FileFrameSource walk(acquisition::readRecording(test::kCmu + "35_01.amc"), 30.0);
  zmq::context_t stage_context(1), context(1);
  Publisher capture(context, "tcp://127.0.0.1:0", PublisherOptions{100000, 0});
  OnlineStageOptions options = test::loopbackStageOptions(capture.endpoint());
  options.hold_us = 40000;
  options.heavy_load_hz = heavy_above_hz;
  OnlineStage stage(stage_context, model, options);
  Subscriber sub(context, SubscriberOptions{100000});
  sub.subscribe("phase/");
  sub.connect(stage.publishEndpoint());

  HoldRun out;
  const auto deadline = MonotonicClock::nowNs() + 30'000'000'000;
  constexpr int kSessions = 10;
  while ((stage.publisherCounters().subscriptions < 1 || stage.counters().sessions < kSessions) &&
         MonotonicClock::nowNs() < deadline) {
    for (int s = 0; s < kSessions; ++s) {
      auto info = walk.sessionInfo("walker" + std::to_string(s), true);
      info.set_epoch(2);
      capture.publish(info);
    }
    stage.poll(20);
  }
  Envelope envelope;
  std::int64_t last_sent_ns = 0, last_arrival_ns = 0;
  auto drain = [&] {
    while (sub.receive(envelope, 0) == ReceiveStatus::Message) {
      const auto& p = std::get<proto::PhaseState>(envelope.message);
      if (p.frame_sequence() >= 4) out.held_ms.push_back((p.latency().published_ns() - p.latency().received_ns()) / 1e6);
      ++out.received;
      last_arrival_ns = MonotonicClock::nowNs();
    }
  };
  // Ten sessions at 20 Hz, one frame every 5 ms in turn, for 1.5 s: 200 frames/s (heavy when
  // heavy_above_hz < 200). A session's next frame comes 50 ms later, after the hold (a session's
  // new frame sends its previous output at once: its PhaseState message is reused).
  proto::MarkerFrame frame;
  for (int k = 0; k < 300; ++k) {
    const int tick = k / kSessions;
    walk.fill(tick % walk.framesPerPass(), static_cast<std::uint32_t>(tick / walk.framesPerPass()), frame);
    frame.set_session("walker" + std::to_string(k % kSessions));
    frame.set_epoch(2);
    frame.set_sequence(static_cast<std::uint64_t>(tick));
    capture.publish(frame);
    ++out.sent;
    last_sent_ns = MonotonicClock::nowNs();
    while (MonotonicClock::nowNs() < last_sent_ns + 5'000'000) {
      stage.poll(1);
      drain();
    }
  }
  // No more input: what is held must still go out, by its deadline.
  const auto quiet_until = MonotonicClock::nowNs() + 1'000'000'000;
  while (out.received < out.sent && MonotonicClock::nowNs() < quiet_until) {
    stage.poll(1);
    drain();
  }
  out.published = stage.counters().phase_published;
  out.last_arrival_after_input_ms = (last_arrival_ns - last_sent_ns) / 1e6;
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
}  // namespace

TEST(OnlineStage, HeldOutputsWaitAtMostTheHoldAndAreNeverLost) {
  ASSERT_FALSE(test::subject07Model().empty());
  const HoldRun held = run(50);  // 200 frames/s is heavy load here
  EXPECT_EQ(held.received, held.sent);
  EXPECT_EQ(held.published, held.sent);
  ASSERT_GT(held.held_ms.size(), 200u);
  // Frames 5 ms apart gathered for up to 40 ms: a typical output waited well over 10 ms...
  EXPECT_GT(median(held.held_ms), 10.0);
  // ...and none much longer than the hold (250 ms of slack for a stalled machine; a deadline that
  // was never kept would hold outputs until the next input, which stopped).
  EXPECT_LT(*std::max_element(held.held_ms.begin(), held.held_ms.end()), 40 + 1 + 250.0);
  EXPECT_LT(held.last_arrival_after_input_ms, 40 + 1 + 250.0);

  // Below the heavy-load rate nothing is held.
  const HoldRun light = run(1e6);
  EXPECT_EQ(light.received, light.sent);
  EXPECT_LT(median(light.held_ms), 5.0);
  std::printf("held: median %.1f ms, max %.1f ms, last output %.1f ms after the last input; not held: median %.2f ms\n",
              median(held.held_ms), *std::max_element(held.held_ms.begin(), held.held_ms.end()),
              held.last_arrival_after_input_ms, median(light.held_ms));
}
}  // namespace ASPACE_TEST_FILE
