// The online stage's per-frame wire work allocates nothing once warm: decoding a real MarkerFrame
// into a reused envelope (a session name longer than std::string's inline buffer included),
// sequence accounting through a kept SequenceStats&, and the state-cache write through a kept slot.
#include <gtest/gtest.h>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/TrcReader.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/Topic.h"
#include "aspace/stream/WireCodec.h"
#include "common/AllocationCounter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::stream;
namespace proto = aspace::proto;

TEST(HotPath, DecodeSequenceAndStateCacheAllocateNothingPerFrame) {
  const aspace::acquisition::FileFrameSource source(
      aspace::acquisition::TrcReader::read(std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc"));
  const std::string session = "subject01_walk1-treadmill";  // 25 characters: beyond the SSO buffer
  const std::string topic = Topic::build(TopicKind::Frames, session);
  std::vector<std::string> payloads;
  for (int k = 0; k < source.framesPerPass(); ++k) {
    proto::MarkerFrame frame;
    source.fill(k, 0, frame);
    frame.set_session(session);
    frame.set_epoch(3);
    frame.set_sequence(k == 40 ? 45 : k);  // a jump to 45, then 41..45 again (stale)
    frame.mutable_latency()->set_capture_ns(1000 + k);  // as capture sends them
    WireCodec::stamp(frame);
    payloads.push_back(frame.SerializeAsString());
  }
  WireCodec codec;
  Envelope envelope;
  SequenceTracker sequences;
  StateCache cache;
  SequenceStats& stats = sequences.stream(session);
  std::string& slot = cache.slot(Topic::build(TopicKind::Phase, session));
  // Warm-up pass: the envelope, the slot and the message's repeated fields reach their sizes.
  for (const auto& payload : payloads) {
    ASSERT_EQ(codec.decode(topic, payload, envelope), DecodeStatus::Ok) << codec.lastError();
    slot.assign(payload);
  }
  if (!aspace::testing::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  aspace::testing::AllocationCounter counter;
  std::uint64_t stale = 0;
  for (const auto& payload : payloads) {
    if (codec.decode(topic, payload, envelope) != DecodeStatus::Ok) break;
    const auto& f = std::get<proto::MarkerFrame>(envelope.message);
    if (SequenceTracker::observe(stats, f.epoch(), f.sequence()).verdict == SequenceVerdict::Stale) ++stale;
    slot.assign(payload);
  }
  const long allocations = counter.count();
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(codec.counters().decoded, 2 * payloads.size());
  EXPECT_EQ(std::get<proto::MarkerFrame>(envelope.message).latency().capture_ns(),
            1000 + static_cast<std::int64_t>(payloads.size()) - 1);
  EXPECT_EQ(envelope.topic.session, session);
  EXPECT_EQ(stats.gaps, 1u);
  EXPECT_EQ(stats.lost, 5u);  // 40..44 (41..44 then arrive late)
  EXPECT_EQ(stale, 5u);  // 41..45: 45 came early
  EXPECT_EQ(stats.received, payloads.size() - 5);
  EXPECT_EQ(sequences.stats(session), &stats);
  std::vector<std::pair<std::string, std::string>> snapshot;
  cache.snapshot(session, snapshot);
  ASSERT_EQ(snapshot.size(), 1u);
  EXPECT_EQ(snapshot[0].second, payloads.back());
}
}  // namespace ASPACE_TEST_FILE
