#include <gtest/gtest.h>

#include "aspace/analysis/MarkerSequence.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::analysis::MarkerSequence;

TEST(MarkerSequence, NewStorageIsAllMissingAndNaN) {
  MarkerSequence m;
  m.labels = {"A", "B"};
  m.resize(3, 2);
  EXPECT_EQ(m.frameCount(), 3);
  EXPECT_TRUE(m.isMissing(2, 1));
  EXPECT_TRUE(std::isnan(m.position(2, 1).x()));
}

TEST(MarkerSequence, SetPositionClearsMissingAndSetMissingRestoresNaN) {
  MarkerSequence m;
  m.labels = {"A", "B"};
  m.resize(2, 2);
  m.setPosition(1, 1, {1.0, 2.0, 3.0});
  EXPECT_FALSE(m.isMissing(1, 1));
  EXPECT_EQ(m.position(1, 1), Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_TRUE(m.isMissing(1, 0));
  m.setMissing(1, 1);
  EXPECT_TRUE(m.isMissing(1, 1));
  EXPECT_TRUE(std::isnan(m.position(1, 1).z()));
  EXPECT_EQ(m.indexOf("B"), 1);
  EXPECT_EQ(m.indexOf("C"), -1);
}
}  // namespace ASPACE_TEST_FILE
