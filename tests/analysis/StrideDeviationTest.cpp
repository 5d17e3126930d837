#include <gtest/gtest.h>

#include <cmath>

#include "aspace/analysis/StrideDeviation.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::analysis::StrideDeviation;

TEST(StrideDeviation, RmsOfOffsetFromInterpolatedReference) {
  Eigen::MatrixXd ref(4, 2);
  ref << 0, 10, 1, 10, 2, 10, 3, 10;  // dimension 0 rises with phase
  StrideDeviation dev(ref);
  const double nan = std::nan("");
  double a[2] = {0.5 + 0.2, 10.0 - 0.3};  // phase 0.125 -> reference (0.5, 10)
  double b[2] = {2.5 - 0.2, nan};         // phase 0.625 -> reference (2.5, 10)
  dev.add(a, 0.125);
  dev.add(b, 0.625);
  Eigen::VectorXd rms(2);
  EXPECT_EQ(dev.finish(rms), 2);
  EXPECT_NEAR(rms[0], 0.2, 1e-12);
  EXPECT_NEAR(rms[1], 0.3, 1e-12);  // only the valid frame counts
  EXPECT_EQ(dev.finish(rms), 0);
  EXPECT_TRUE(std::isnan(rms[0]));
}
}  // namespace ASPACE_TEST_FILE
