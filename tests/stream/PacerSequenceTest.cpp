// Pacer schedule arithmetic (absolute, no drift) and real sleeping; SequenceTracker gap accounting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Pacer.h"
#include "aspace/stream/SequenceTracker.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::stream;

TEST(Pacer, AbsoluteScheduleHasNoDriftOverAnHour) {
  Pacer pacer(30.0);
  pacer.start(1'000);
  EXPECT_EQ(pacer.dueNs(0), 1'000);
  EXPECT_EQ(pacer.dueNs(1), 1'000 + 33'333'333);
  EXPECT_EQ(pacer.dueNs(2), 1'000 + 66'666'667);
  EXPECT_EQ(pacer.dueNs(3), 1'000 + 100'000'000);
  EXPECT_EQ(pacer.dueNs(108'000), 1'000 + 3'600'000'000'000);  // one hour of 30 Hz frames: exact
  // Adding the rounded period instead would be 108000 * 1/3 ns = 36 us off after an hour.
  EXPECT_EQ(pacer.dueNs(108'000) - pacer.dueNs(107'999), 33'333'333);

  Pacer fast(30.0, 2.0);
  fast.start(0);
  EXPECT_EQ(fast.dueNs(108'000), 1'800'000'000'000);
  Pacer ntsc(29.97);
  ntsc.start(0);
  EXPECT_EQ(ntsc.dueNs(107'892), std::llround(107'892 * 1e9 / 29.97));  // 3600 s
  EXPECT_EQ(ntsc.remainingNs(1, 0), ntsc.dueNs(1));
  EXPECT_THROW(Pacer(0.0), std::invalid_argument);
  EXPECT_THROW(Pacer(30.0, -1.0), std::invalid_argument);
  EXPECT_THROW(Pacer(30.0, std::nan("")), std::invalid_argument);
}

TEST(Pacer, NeverReleasesEarlyAndCatchesUpWithoutSleepingWhenLate) {
  // Timing assertions that hold on a loaded machine: a frame is never released before it is due,
  // and a frame already overdue (the process stalled) is released without sleeping, so a stall
  // delays the frames during it but does not shift the rest of the schedule (no drift).
  Pacer pacer(200.0);  // 5 ms period
  pacer.start(MonotonicClock::nowNs());
  for (std::uint64_t k = 0; k < 20; ++k) {
    pacer.sleepUntilDue(k);
    EXPECT_GE(MonotonicClock::nowNs(), pacer.dueNs(k)) << "frame " << k << " released early";
  }
  pacer.start(MonotonicClock::nowNs() - 10'000'000'000);  // 10 s behind: 2000 frames overdue
  const std::int64_t t0 = MonotonicClock::nowNs();
  for (std::uint64_t k = 0; k < 1000; ++k) pacer.sleepUntilDue(k);
  const double ms = (MonotonicClock::nowNs() - t0) / 1e6;
  EXPECT_LT(ms, 1000.0) << "1000 overdue frames should not sleep (a relative pacer would take 5 s)";
}

TEST(SequenceTracker, CountsGapsStaleAndRestarts) {
  SequenceTracker t;
  EXPECT_EQ(t.observe("frames/a", 7, 10).verdict, SequenceVerdict::First);  // late joiner: no gap
  EXPECT_EQ(t.observe("frames/a", 7, 11).verdict, SequenceVerdict::InOrder);
  const auto gap = t.observe("frames/a", 7, 15);
  EXPECT_EQ(gap.verdict, SequenceVerdict::Gap);
  EXPECT_EQ(gap.lost, 3u);
  EXPECT_EQ(t.observe("frames/a", 7, 15).verdict, SequenceVerdict::Stale);
  EXPECT_EQ(t.observe("frames/a", 7, 12).verdict, SequenceVerdict::Stale);
  EXPECT_EQ(t.observe("frames/a", 8, 0).verdict, SequenceVerdict::Restart);  // publisher restarted
  EXPECT_EQ(t.observe("frames/a", 8, 1).verdict, SequenceVerdict::InOrder);
  EXPECT_EQ(t.observe("frames/b", 7, 0).verdict, SequenceVerdict::First);    // streams are independent
  EXPECT_EQ(t.observe("frames/b", 7, 2).lost, 1u);
  const SequenceStats* a = t.stats("frames/a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->received, 5u);
  EXPECT_EQ(a->gaps, 1u);
  EXPECT_EQ(a->lost, 3u);
  EXPECT_EQ(a->stale, 2u);
  EXPECT_EQ(a->restarts, 1u);
  EXPECT_EQ(a->first_sequence, 0u);
  EXPECT_EQ(t.total().lost, 4u);
  EXPECT_EQ(t.total().gaps, 2u);
  EXPECT_EQ(t.stats("frames/c"), nullptr);
}

TEST(SequenceTracker, ImplausibleJumpsAreSuspectAndNeverMoveTheBaseline) {
  SequenceTracker t;
  EXPECT_EQ(t.observe("s", 7, 0).verdict, SequenceVerdict::First);
  EXPECT_EQ(t.observe("s", 7, 1).verdict, SequenceVerdict::InOrder);
  // A forged number far ahead (2^64 - 2), then one far behind: both ignored, the run goes on.
  EXPECT_EQ(t.observe("s", 7, ~0ull - 1).verdict, SequenceVerdict::Suspect);
  EXPECT_EQ(t.observe("s", 7, 2).verdict, SequenceVerdict::InOrder);
  EXPECT_EQ(t.observe("s", 7, 1ull << 63).verdict, SequenceVerdict::Suspect);
  EXPECT_EQ(t.observe("s", 7, 3).verdict, SequenceVerdict::InOrder);
  // The largest plausible gap is still loss.
  const auto gap = t.observe("s", 7, 3 + SequenceTracker::kMaxPlausibleJump + 1);
  EXPECT_EQ(gap.verdict, SequenceVerdict::Gap);
  EXPECT_EQ(gap.lost, SequenceTracker::kMaxPlausibleJump);
  const SequenceStats* s = t.stats("s");
  EXPECT_EQ(s->suspect, 2u);
  EXPECT_EQ(s->stale, 0u);
  EXPECT_EQ(s->lost, SequenceTracker::kMaxPlausibleJump);
}

TEST(SequenceTracker, AnUnbrokenRunFromASuspectNumberRebasesThere) {
  // The forged number came first: genuine numbers look implausibly far back until kConfirmRun of
  // them in a row show the baseline was the wrong one.
  SequenceTracker t;
  EXPECT_EQ(t.observe("s", 7, ~0ull - 1).verdict, SequenceVerdict::First);
  for (std::uint64_t k = 0; k + 1 < SequenceTracker::kConfirmRun; ++k)
    EXPECT_EQ(t.observe("s", 7, 100 + k).verdict, SequenceVerdict::Suspect) << k;
  EXPECT_EQ(t.observe("s", 7, 100 + SequenceTracker::kConfirmRun - 1).verdict, SequenceVerdict::Restart);
  EXPECT_EQ(t.observe("s", 7, 100 + SequenceTracker::kConfirmRun).verdict, SequenceVerdict::InOrder);
  EXPECT_EQ(t.stats("s")->lost, 0u);
  // Scattered suspect numbers never make a run.
  SequenceTracker u;
  u.observe("s", 7, 0);
  for (std::uint64_t k = 1; k < 100; ++k) {
    EXPECT_EQ(u.observe("s", 7, k).verdict, SequenceVerdict::InOrder);
    EXPECT_EQ(u.observe("s", 7, (1ull << 62) + k).verdict, SequenceVerdict::Suspect);  // interleaved with genuine ones
  }
  EXPECT_EQ(u.stats("s")->restarts, 0u);
}

TEST(SequenceTracker, TwoPublishersOfOneStreamAreDetectedNotCountedAsRestarts) {
  SequenceTracker t;
  EXPECT_EQ(t.observe("s", 100, 0).verdict, SequenceVerdict::First);
  EXPECT_EQ(t.observe("s", 100, 1).verdict, SequenceVerdict::InOrder);
  EXPECT_EQ(t.observe("s", 200, 0).verdict, SequenceVerdict::Restart);  // looks like one, at first
  const auto back = t.observe("s", 100, 2);                              // ... until the first speaks again
  EXPECT_EQ(back.verdict, SequenceVerdict::InOrder);
  EXPECT_TRUE(back.conflict);
  for (std::uint64_t k = 1; k < 50; ++k) {
    EXPECT_EQ(t.observe("s", 200, k).verdict, SequenceVerdict::Rival);
    const auto o = t.observe("s", 100, 2 + k);
    EXPECT_EQ(o.verdict, SequenceVerdict::InOrder);
    EXPECT_FALSE(o.conflict);  // said once
  }
  const SequenceStats* s = t.stats("s");
  EXPECT_EQ(s->restarts, 1u);
  EXPECT_EQ(s->rival, 49u);
  EXPECT_EQ(s->lost, 0u);
  EXPECT_EQ(s->rival_epoch, 200u);
  // The followed publisher stops: after kHandoverRun of the rival's in a row, the rival is followed.
  for (std::uint64_t k = 0; k + 1 < SequenceTracker::kHandoverRun; ++k)
    EXPECT_EQ(t.observe("s", 200, 50 + k).verdict, SequenceVerdict::Rival);
  EXPECT_EQ(t.observe("s", 200, 50 + SequenceTracker::kHandoverRun - 1).verdict, SequenceVerdict::Restart);
  EXPECT_EQ(t.observe("s", 200, 50 + SequenceTracker::kHandoverRun).verdict, SequenceVerdict::InOrder);
  // A real restart (the old run never comes back) is one restart, as before.
  SequenceTracker r;
  r.observe("s", 1, 0);
  r.observe("s", 1, 1);
  EXPECT_EQ(r.observe("s", 2, 0).verdict, SequenceVerdict::Restart);
  for (std::uint64_t k = 1; k < 10; ++k) EXPECT_EQ(r.observe("s", 2, k).verdict, SequenceVerdict::InOrder);
  EXPECT_EQ(r.stats("s")->restarts, 1u);
  EXPECT_EQ(r.stats("s")->rival, 0u);
}

TEST(Endpoint, PortsOutsideTheRangeAreRefused) {
  using aspace::stream::Endpoint;
  EXPECT_EQ(Endpoint::normalise("5555"), "tcp://127.0.0.1:5555");
  EXPECT_EQ(Endpoint::normalise(":65535"), "tcp://127.0.0.1:65535");
  EXPECT_EQ(Endpoint::normalise("tcp://127.0.0.1:0"), "tcp://127.0.0.1:0");  // any free port, when binding
  for (const char* bad : {"99999", "0", "65536", "123456789012", "tcp://127.0.0.1:99999", "tcp://*:70000"}) {
    try {
      Endpoint::normalise(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("is outside 1-65535"), std::string::npos) << e.what();
    }
  }
}
}  // namespace ASPACE_TEST_FILE
