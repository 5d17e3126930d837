// The per-frame (online) posture path on a real recording: agreement with the offline path once
// the causal heading has settled, and no heap allocation per frame.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/PostureExtractor.h"
#include "aspace/analysis/Resampler.h"
#include "aspace/analysis/UpAxisDetector.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// Counts allocations made while g_counting is set (this test binary only).
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace aspace;
using namespace aspace::analysis;

TEST(OnlinePosture, RealWalkAgreesWithOfflineAndAllocatesNothing) {
  const auto r = acquisition::readRecording(std::string(ASPACE_DATA_DIR) + "/amc/cmu/35_03.amc");
  const MarkerSequence m = Resampler(30.0).resample(r.markers);
  const MarkerSetChoice c = MarkerSetCatalog::choose(m);
  UpAxisDetector up;
  up.compute(m, c.binding);
  PostureExtractor::Options o;
  o.to_internal = up.upAxis().toInternal();
  const PostureSequence offline = PostureExtractor(c.binding, o, 30.0).extractAll(m);
  o.leg_length_m = offline.leg_length_m;  // same u normalisation as offline
  PostureExtractor online(c.binding, o, 30.0);
  double x[37];
  int valid = 0;
  double worst = 0.0;
  g_allocations = 0;
  for (int f = 0; f < m.frameCount(); ++f) {
    g_counting = true;
    const bool ok = online.extract(m.positions.row(f).data(), x);
    g_counting = false;
    valid += ok;
    if (!ok || f < 45 || !offline.valid[f]) continue;  // heading filter settles in ~1.5 s
    for (int i = 0; i < 37; ++i) worst = std::max(worst, std::abs(x[i] - offline.values(f, i)));
  }
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(valid, m.frameCount());
  // Measured 0.074 rad: the causal and centred headings differ by a few degrees of yaw, which moves
  // latitude/longitude of the near-horizontal hip and shoulder limbs by as much.
  EXPECT_LT(worst, 0.1);
  std::printf("online vs offline (35_03.amc, after 1.5 s): worst %.4f rad\n", worst);
}
