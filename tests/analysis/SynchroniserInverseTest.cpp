// Synchroniser::curvePhase, the inverse warp at any reference phase (used to place the clinical
// angles on 0-100 % of the gait cycle): it agrees with the output samples' phases and undoes warp().
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/SyntheticGait.h"
#include "aspace/analysis/ActionModelTrainer.h"
#include "aspace/analysis/StrideManifold.h"
#include "aspace/analysis/Synchroniser.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;
using aspace::testing::SyntheticGait;

TEST(SynchroniserInverse, CurvePhaseIsTheInverseWarpEverywhere) {
  SyntheticGait gait;
  std::vector<Stride> straight;
  for (int i = 0; i < 6; ++i) straight.push_back(gait.stride(1.0 + 0.04 * i, 0.0, 1e-4, 20 + i));
  ActionModelTrainer trainer;
  trainer.compute(straight);
  ASSERT_EQ(trainer.info(), ActionModelTrainer::Status::Ok) << trainer.message();
  const ActionModel& model = trainer.model();
  Synchroniser sync(model.synchronisationReference());
  EXPECT_TRUE(std::isnan(sync.curvePhase(0.3)));  // before compute()
  const Stride s = gait.stride(1.13, 0.4, 0.0, 5);
  StrideManifold g;
  ASSERT_EQ(g.compute(model.aspace().projectRows(s.postures), s.valid).info(), StrideManifold::Status::Ok);
  ASSERT_EQ(sync.compute(g.spline()).info(), Synchroniser::Status::Ok);
  const int U = static_cast<int>(sync.samplePhases().size());
  for (int i = 0; i < U; ++i) EXPECT_DOUBLE_EQ(sync.curvePhase(static_cast<double>(i) / U), sync.samplePhases()(i));
  for (double ref = 0.0; ref < 1.0; ref += 0.0137) {
    const double phi = sync.curvePhase(ref);
    ASSERT_GE(phi, 0.0);
    ASSERT_LT(phi, 1.0);
    double back = sync.warp(phi) - ref;
    back -= std::round(back);
    EXPECT_NEAR(back, 0.0, 1e-6) << "s " << ref;
  }
  EXPECT_DOUBLE_EQ(sync.curvePhase(1.25), sync.curvePhase(0.25));  // wrapped
}
}  // namespace ASPACE_TEST_FILE
