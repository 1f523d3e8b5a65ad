#include "georeg/odometry/local_map.h"

#include <gtest/gtest.h>

#include <cmath>

namespace georeg::odometry {
namespace {

// Body-frame points: a floor 3 m below (ground), a wall 5 m ahead (building), a bush (vegetation).
sensors::PointCloud body_cloud() {
  sensors::PointCloud c;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) {
      c.xyz.emplace_back(-3.0f + 0.1f * i, -3.0f + 0.1f * j, -3.0f);
      c.label.push_back(1);
      c.xyz.emplace_back(5.0f, -3.0f + 0.1f * i, -3.0f + 0.1f * j);
      c.label.push_back(2);
    }
  for (int i = 0; i < 100; ++i) {
    c.xyz.emplace_back(2.0f + 0.01f * i, 1.0f, -2.0f);
    c.label.push_back(3);
  }
  return c;
}

Eigen::Isometry3d at_x(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0.0, 10.0);
  return T;
}

TEST(LocalMap, AddsAScanOnlyAfterTauAndClosesAfterThePathLength) {
  LocalMapConfig c;  // tau 0.5 m, 15 m, 10 s
  c.points_voxel_m = 0.0;
  LocalMapBuilder b(c);
  const auto cloud = body_cloud();
  const Eigen::Vector3d origin_body(0.0, 0.0, 0.12);
  std::optional<LocalMap> m;
  int k = 0;
  for (; k < 200 && !m; ++k) m = b.add(static_cast<std::size_t>(k), 0.1 * k, at_x(0.25 * k), cloud, origin_body);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(k - 1, 60);  // 60 steps of 0.25 m = 15 m of path
  EXPECT_DOUBLE_EQ(m->path_length_m, 15.0);
  EXPECT_EQ(m->scans_offered, 61u);
  // 0.5 m is not "more than tau": every third scan (0.75 m) is added.
  ASSERT_EQ(m->scans.size(), 21u);
  for (std::size_t i = 0; i < m->scans.size(); ++i) EXPECT_EQ(m->scans[i].index, 3 * i);
  EXPECT_EQ(m->ref_scan_index, 30u);  // the middle added scan
  EXPECT_DOUBLE_EQ(m->t_ref, 3.0);
  EXPECT_DOUBLE_EQ(m->t_begin, 0.0);
  EXPECT_DOUBLE_EQ(m->t_end, 6.0);
  EXPECT_NEAR(m->T_odom_body_ref.translation().x(), 7.5, 1e-12);
  // Ground + building kept, vegetation dropped; points and origins in odom.
  EXPECT_EQ(m->scans[1].points_odom.size(), 7200u);
  EXPECT_NEAR(m->scans[1].origin_odom.x(), 0.75, 1e-12);
  EXPECT_NEAR(m->scans[1].origin_odom.z(), 10.12, 1e-12);
  EXPECT_NEAR(m->scans[1].points_odom[0].x(), 0.75f - 3.0f, 1e-5f);
  EXPECT_NEAR(m->scans[1].points_odom[0].z(), 7.0f, 1e-5f);
  EXPECT_EQ(m->ground_points_odom.size(), 21u * 3600u);
  for (const auto& p : m->ground_points_odom) EXPECT_NEAR(p.z(), 7.0f, 1e-5f);
  // The surfel map is finalized with the configured (model) levels.
  EXPECT_FALSE(m->surfels.dirty());
  ASSERT_EQ(m->surfels.num_levels(), c.surfels.cell_sizes_m.size());
  EXPECT_GT(m->surfels.surfels(m->surfels.num_levels() - 1).size(), 100u);
  EXPECT_EQ(m->num_points(), 21u * 7200u);
  // The next scan starts the next local map.
  auto m2 = b.add(61, 6.1, at_x(15.25), cloud, origin_body);
  EXPECT_FALSE(m2.has_value());
  auto last = b.finish();
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->id, 1u);
  EXPECT_EQ(last->scans.size(), 1u);
  EXPECT_EQ(last->scans[0].index, 61u);
  EXPECT_FALSE(b.finish().has_value());
}

TEST(LocalMap, HoveringClosesAfterTheDurationWithOneScan) {
  LocalMapConfig c;
  c.points_voxel_m = 0.2;
  LocalMapBuilder b(c);
  const auto cloud = body_cloud();
  std::optional<LocalMap> m;
  int k = 0;
  for (; k < 500 && !m; ++k) m = b.add(static_cast<std::size_t>(k), 100.0 + 0.1 * k, at_x(0.001 * (k % 2)), cloud, {});
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(k - 1, 100);  // 10 s
  EXPECT_EQ(m->scans.size(), 1u);
  EXPECT_LT(m->scans[0].points_odom.size(), 7200u);  // voxel-filtered (0.2 m)
  EXPECT_GT(m->scans[0].points_odom.size(), 1500u);
}

TEST(LocalMap, WithoutLabelsEverythingIsKeptAndThereAreNoGroundPoints) {
  LocalMapConfig c;
  c.points_voxel_m = 0.0;
  LocalMapBuilder b(c);
  auto cloud = body_cloud();
  cloud.label.clear();
  b.add(0, 0.0, at_x(0.0), cloud, {});
  auto m = b.finish();
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->scans[0].points_odom.size(), cloud.size());
  EXPECT_TRUE(m->ground_points_odom.empty());
}

TEST(LocalMap, MinScansDropsShortMaps) {
  LocalMapConfig c;
  c.min_scans = 3;
  LocalMapBuilder b(c);
  b.add(0, 0.0, at_x(0.0), body_cloud(), {});
  EXPECT_FALSE(b.finish().has_value());
  EXPECT_EQ(b.dropped(), 1u);
}

}  // namespace
}  // namespace georeg::odometry
