#include "georeg/odometry/voxel_grid.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <set>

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

TEST(VoxelGrid, SameAsAnOrderedSetOnManyRandomPoints) {
  // Many points per voxel and many voxels (the hash table grows and probes).
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  std::vector<Eigen::Vector3f> pts(60000);
  for (auto& p : pts) p = Eigen::Vector3f(u(rng), u(rng), 0.1f * u(rng));
  for (double voxel : {0.25, 1.0, 2.0}) {
    std::set<std::array<long long, 3>> seen;
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      std::array<long long, 3> c;
      for (int a = 0; a < 3; ++a) c[a] = static_cast<long long>(std::floor(static_cast<double>(pts[i][a]) / voxel));
      if (seen.insert(c).second) expected.push_back(i);
    }
    EXPECT_EQ(voxel_downsample_indices(pts, voxel), expected) << "voxel " << voxel;
  }
}

}  // namespace
}  // namespace georeg::odometry
