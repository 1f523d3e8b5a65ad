#include "georeg/filter/evaluation.h"

#include <gtest/gtest.h>

namespace georeg::filter {
namespace {

TEST(KeepScore, CountsAgainstReferenceLabels) {
  // labels: ground, building, vegetation, person, unknown, ground
  const std::vector<std::uint8_t> ref = {1, 2, 3, 4, 0, 1};
  const std::vector<std::uint8_t> mask = {1, 0, 1, 0, 1, 1};
  const KeepScore s = score_keep_mask(mask, ref, FilterConfig{});
  EXPECT_EQ(s.true_positive, 2u);
  EXPECT_EQ(s.false_positive, 1u);
  EXPECT_EQ(s.false_negative, 1u);
  EXPECT_EQ(s.true_negative, 1u);
  EXPECT_EQ(s.unlabelled, 1u);
  EXPECT_DOUBLE_EQ(s.precision(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall(), 2.0 / 3.0);
  EXPECT_EQ(s.total[1], 2u);
  EXPECT_EQ(s.kept[1], 2u);
  EXPECT_EQ(s.kept[2], 0u);
  KeepScore sum = s;
  sum += s;
  EXPECT_EQ(sum.true_positive, 4u);
  EXPECT_DOUBLE_EQ(sum.precision(), s.precision());
  // Ground not wanted: kept ground points are false positives.
  FilterConfig only_building;
  only_building.keep_ground = false;
  const KeepScore b = score_keep_mask(mask, ref, only_building);
  EXPECT_EQ(b.true_positive, 0u);
  EXPECT_EQ(b.false_positive, 3u);
  EXPECT_THROW(score_keep_mask({1}, ref, FilterConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace georeg::filter
