// The per-frame (online) posture path on a real recording: agreement with the offline path once
// the causal heading has settled, and no heap allocation per frame.
#include <gtest/gtest.h>

#include <cmath>

#include "aspace/acquisition/RecordingReader.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/analysis/PostureExtractor.h"
#include "aspace/analysis/Resampler.h"
#include "aspace/analysis/UpAxisDetector.h"
#include "common/AllocationCounter.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)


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
  long allocations = 0;
  for (int f = 0; f < m.frameCount(); ++f) {
    bool ok;
    {
      aspace::testing::AllocationCounter counter;
      ok = online.extract(m.positions.row(f).data(), x);
      allocations += counter.count();
    }
    valid += ok;
    if (!ok || f < 45 || !offline.valid[f]) continue;  // heading filter settles in ~1.5 s
    for (int i = 0; i < 37; ++i) worst = std::max(worst, std::abs(x[i] - offline.values(f, i)));
  }
  if (aspace::testing::allocationCountingAvailable()) {
    EXPECT_EQ(allocations, 0);
  }
  EXPECT_EQ(valid, m.frameCount());
  // Measured 0.074 rad: the causal and centred headings differ by a few degrees of yaw, which moves
  // latitude/longitude of the near-horizontal hip and shoulder limbs by as much.
  EXPECT_LT(worst, 0.1);
  std::printf("online vs offline (35_03.amc, after 1.5 s): worst %.4f rad\n", worst);
}
}  // namespace ASPACE_TEST_FILE
