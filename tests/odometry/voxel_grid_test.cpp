#include "georeg/odometry/voxel_grid.h"

#include <gtest/gtest.h>

#include <cmath>

namespace georeg::odometry {
namespace {

TEST(VoxelGrid, KeepsTheFirstPointOfEveryVoxel) {
  std::vector<Eigen::Vector3f> pts{{0.05f, 0.05f, 0.05f}, {0.09f, 0.01f, 0.02f}, {0.15f, 0.0f, 0.0f},
                                   {-0.05f, 0.0f, 0.0f},  {0.11f, 0.0f, 0.0f},  {100.01f, -3.99f, 7.0f}};
  const auto idx = voxel_downsample_indices(pts, 0.1);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 2, 3, 5}));
  const auto kept = voxel_downsample(pts, 0.1);
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_EQ(kept[1], pts[2]);
}

TEST(VoxelGrid, DropsNonFinitePointsAndKeepsAllWithoutVoxel) {
  std::vector<Eigen::Vector3f> pts{{0.0f, 0.0f, 0.0f}, {NAN, 0.0f, 0.0f}, {0.0f, INFINITY, 0.0f}, {0.0f, 0.0f, 0.0f}};
  EXPECT_EQ(voxel_downsample_indices(pts, 1.0), (std::vector<std::size_t>{0}));
  EXPECT_EQ(voxel_downsample_indices(pts, 0.0), (std::vector<std::size_t>{0, 3}));
}

TEST(VoxelGrid, CountMatchesOccupiedCellsOfAGrid) {
  // A 2 m x 2 m plane sampled every 1 cm: 0.25 m voxels -> 8 x 8 cells.
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) pts.emplace_back(0.005f + 0.01f * i, 0.005f + 0.01f * j, 0.3f);
  EXPECT_EQ(voxel_downsample(pts, 0.25).size(), 64u);
}

}  // namespace
}  // namespace georeg::odometry
