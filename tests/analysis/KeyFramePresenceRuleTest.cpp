#include "aspace/analysis/KeyFramePresenceRule.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::analysis;

// The rule of issue 18: keep key-frames present in >= the share of resamples; keep back the most
// present when fewer than the p-action's minimum would remain.
TEST(KeyFramePresenceRule, DropsKeyFramesBelowTheShare) {
  KeyFramePresenceRule rule;  // default share 0.8, at least 3 key-frames
  EXPECT_EQ(rule.options().minPresence, 0.8);
  // The CMU model's presences over 200 resamples (docs/aspace-model.md): only 82.6 % (index 5) is rare.
  rule.compute({1.0, 1.0, 0.97, 0.995, 0.98, 0.65});
  ASSERT_EQ(rule.info(), KeyFramePresenceRule::Status::Ok);
  EXPECT_EQ(rule.kept(), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(rule.dropped(), (std::vector<int>{5}));
  EXPECT_TRUE(rule.keptBelowRule().empty());
  // Exactly at the share is kept ("present in >= S").
  rule.compute({0.8, 0.79, 1.0, 1.0});
  EXPECT_EQ(rule.kept(), (std::vector<int>{0, 2, 3}));
  EXPECT_EQ(rule.dropped(), (std::vector<int>{1}));
  // Share 0 keeps everything, even a key-frame never seen again.
  KeyFramePresenceRule none({0.0, 3});
  none.compute({0.0, 0.5, 1.0});
  EXPECT_EQ(none.kept(), (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(none.dropped().empty());
}

TEST(KeyFramePresenceRule, KeepsTheMostPresentBackWhenTooFewRemain) {
  KeyFramePresenceRule rule({0.9, 3});
  // Only index 3 passes; 1 (0.7) and then 0 and 4 (0.6 each: the earlier wins) are candidates.
  rule.compute({0.6, 0.7, 0.1, 0.95, 0.6});
  ASSERT_EQ(rule.info(), KeyFramePresenceRule::Status::Ok);
  EXPECT_EQ(rule.kept(), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(rule.keptBelowRule(), (std::vector<int>{0, 1}));
  EXPECT_EQ(rule.dropped(), (std::vector<int>{2, 4}));
  // Fewer detected than the minimum: nothing to drop, all kept below the rule.
  rule.compute({0.2, 0.3});
  EXPECT_EQ(rule.kept(), (std::vector<int>{0, 1}));
  EXPECT_TRUE(rule.dropped().empty());
  EXPECT_EQ(rule.keptBelowRule().size(), 2u);
}

TEST(KeyFramePresenceRule, RefusesSharesAndPresencesOutsideZeroToOne) {
  KeyFramePresenceRule bad({1.5, 3});
  bad.compute({1.0, 1.0, 1.0});
  EXPECT_EQ(bad.info(), KeyFramePresenceRule::Status::InvalidShare);
  EXPECT_TRUE(bad.kept().empty());
  KeyFramePresenceRule rule;
  rule.compute({1.0, std::nan(""), 1.0});
  EXPECT_EQ(rule.info(), KeyFramePresenceRule::Status::InvalidPresence);
  rule.compute({1.0, -0.1, 1.0});
  EXPECT_EQ(rule.info(), KeyFramePresenceRule::Status::InvalidPresence);
}
}  // namespace ASPACE_TEST_FILE
