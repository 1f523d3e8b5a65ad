#include "georeg/sensors/point_cloud.h"

#include <gtest/gtest.h>

#include <limits>

using georeg::sensors::PointCloud;

TEST(PointCloud, DropNonFiniteKeepsFieldsAligned) {
  PointCloud c;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.xyz = {{1, 2, 3}, {nan, 0, 0}, {4, 5, 6}, {0, std::numeric_limits<float>::infinity(), 0}};
  c.time_s = {0.0f, 0.1f, 0.2f, 0.3f};
  c.ring = {1, 2, 3, 4};
  EXPECT_EQ(c.drop_non_finite(), 2u);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c.xyz[1].x(), 4.0f);
  EXPECT_FLOAT_EQ(c.time_s[1], 0.2f);
  EXPECT_EQ(c.ring[1], 3);
  EXPECT_FALSE(c.has_label());
}

TEST(PointCloud, InconsistentFieldSizeNamesTheField) {
  PointCloud c;
  c.xyz = {{1, 2, 3}, {4, 5, 6}};
  c.ring = {1};
  try {
    c.check_consistent();
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'ring'"), std::string::npos) << e.what();
  }
}
