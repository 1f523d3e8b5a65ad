#include "georeg/filter/voxel_features.h"

#include <gtest/gtest.h>

#include <random>

#include "georeg/filter/segments.h"

namespace georeg::filter {
namespace {

std::vector<std::uint8_t> all_valid(std::size_t n) { return std::vector<std::uint8_t>(n, 1); }

TEST(VoxelHash, InsertFindAndGrowKeepDenseIndices) {
  VoxelHash h(2);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(h.insert(voxel_key(Eigen::Vector3i(i, -i, 3 * i))), i);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(h.find(voxel_key(Eigen::Vector3i(i, -i, 3 * i))), i);
  EXPECT_EQ(h.insert(voxel_key(Eigen::Vector3i(5, -5, 15))), 5);
  EXPECT_EQ(h.find(voxel_key(Eigen::Vector3i(1, 1, 1))), VoxelHash::kNone);
  EXPECT_EQ(h.size(), 1000u);
  // Distinct coordinates give distinct keys, negative ones included.
  EXPECT_NE(voxel_key(Eigen::Vector3i(-1, 0, 0)), voxel_key(Eigen::Vector3i(0, -1, 0)));
  EXPECT_FALSE(voxel_coord_in_range(Eigen::Vector3i(1 << 21, 0, 0)));
}

TEST(VoxelFeatures, PlaneIsPlanarWithItsNormalBlobAndLineAreNot) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::normal_distribution<float> noise(0.f, 0.01f);
  const Eigen::Vector3f n = Eigen::Vector3f(0.3f, -0.2f, 1.f).normalized();
  const Eigen::Vector3f t1 = n.unitOrthogonal(), t2 = n.cross(t1);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 4000; ++i) pts.push_back(Eigen::Vector3f(0, 0, 10) + 4 * u(rng) * t1 + 4 * u(rng) * t2 + noise(rng) * n);
  const std::size_t n_plane = pts.size();
  for (int i = 0; i < 3000; ++i) pts.push_back(Eigen::Vector3f(20, 0, 0) + 1.5f * Eigen::Vector3f(u(rng), u(rng), u(rng)));
  const std::size_t n_blob = pts.size();
  for (int i = 0; i < 1000; ++i) pts.push_back(Eigen::Vector3f(-20, 0, 5 * u(rng)) + Eigen::Vector3f(noise(rng), noise(rng), 0));
  GeometricConfig c;
  std::size_t oor = 99;
  const VoxelFeatures vf = compute_voxel_features(pts, all_valid(pts.size()), c, &oor);
  EXPECT_EQ(oor, 0u);
  auto share_planar = [&](std::size_t b, std::size_t e) {
    std::size_t k = 0;
    for (std::size_t i = b; i < e; ++i) k += vf.voxels[static_cast<std::size_t>(vf.point_voxel[i])].planar;
    return static_cast<double>(k) / static_cast<double>(e - b);
  };
  EXPECT_GE(share_planar(0, n_plane), 0.9);
  EXPECT_LE(share_planar(n_plane, n_blob), 0.05);
  EXPECT_LE(share_planar(n_blob, pts.size()), 0.05);
  for (std::size_t i = 0; i < n_plane; i += 50) {
    const Voxel& v = vf.voxels[static_cast<std::size_t>(vf.point_voxel[i])];
    if (v.planar) {
      EXPECT_GT(std::abs(v.normal.dot(n)), 0.99f);
    }
  }
}

TEST(VoxelFeatures, InvalidAndOutOfRangePointsAreSkipped) {
  std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1e7f, 0, 0}, {0.1f, 0, 0}, {0, -3e38f, 0}};
  std::vector<std::uint8_t> valid = {1, 1, 0, 1};
  std::size_t oor = 0;
  const VoxelFeatures vf = compute_voxel_features(pts, valid, GeometricConfig{}, &oor);
  EXPECT_EQ(oor, 2u);
  EXPECT_EQ(vf.point_voxel[3], VoxelHash::kNone);
  EXPECT_EQ(vf.voxels.size(), 1u);
  EXPECT_EQ(vf.point_voxel[1], VoxelHash::kNone);
  EXPECT_EQ(vf.point_voxel[2], VoxelHash::kNone);
  EXPECT_EQ(vf.voxels[0].points, 1);
  EXPECT_FALSE(vf.voxels[0].planar);  // one point: no normal
}

TEST(Segments, BigWallIsBuildingCarSideIsNot) {
  // A 12 m x 8 m wall and a 4.4 m x 1.3 m car side, both vertical planes.
  std::vector<Eigen::Vector3f> pts;
  for (float x = 0; x < 12; x += 0.1f)
    for (float z = 0; z < 8; z += 0.1f) pts.emplace_back(x, 0.f, z);
  const std::size_t n_wall = pts.size();
  for (float x = 20; x < 24.4f; x += 0.1f)
    for (float z = 0.2f; z < 1.5f; z += 0.1f) pts.emplace_back(x, 0.f, z);
  GeometricConfig c;
  const VoxelFeatures vf = compute_voxel_features(pts, all_valid(pts.size()), c, nullptr);
  std::vector<VoxelExtent> ext(vf.voxels.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    auto& e = ext[static_cast<std::size_t>(vf.point_voxel[i])];
    e.box.extend(pts[i]);
    e.top_above_ground_m = std::max(e.top_above_ground_m, pts[i].z());  // ground at z = 0
  }
  const Segmentation s = segment_planar_voxels(vf, ext, c);
  auto is_building = [&](std::size_t i) {
    const std::int32_t id = s.voxel_segment[static_cast<std::size_t>(vf.point_voxel[i])];
    return id >= 0 && s.segments[static_cast<std::size_t>(id)].building;
  };
  std::size_t wall_b = 0, car_b = 0;
  for (std::size_t i = 0; i < n_wall; ++i) wall_b += is_building(i);
  for (std::size_t i = n_wall; i < pts.size(); ++i) car_b += is_building(i);
  EXPECT_GE(static_cast<double>(wall_b) / static_cast<double>(n_wall), 0.9);
  EXPECT_EQ(car_b, 0u);
}

}  // namespace
}  // namespace georeg::filter

namespace georeg::filter {
namespace {

// A flat 2.5 m facet embedded in a tree crown (more leaf clumps right in front
// of and behind it, as in the simulator's crowns) is planar and big enough,
// but not a building: its purity is low. The same facet alone is building.
TEST(Segments, FacetInsideACrownIsNotBuildingAloneItIs) {
  std::vector<Eigen::Vector3f> facet, clumps;
  const Eigen::Vector3f c(0.1f, 0.2f, 8.1f);
  const Eigen::Vector3f a = Eigen::Vector3f(1, 0.3f, 0.5f).normalized();
  const Eigen::Vector3f b = a.unitOrthogonal();
  const Eigen::Vector3f n = a.cross(b);
  for (float s = -1.25f; s <= 1.25f; s += 0.05f)
    for (float t = -1.25f; t <= 1.25f; t += 0.05f) {
      facet.push_back(c + s * a + t * b);
      for (float off : {-0.6f, 0.6f}) clumps.push_back(c + s * a + t * b + off * n);
    }
  GeometricConfig cfg;
  auto building_share = [&](const std::vector<Eigen::Vector3f>& pts, std::size_t n_facet) {
    const VoxelFeatures vf = compute_voxel_features(pts, std::vector<std::uint8_t>(pts.size(), 1), cfg, nullptr);
    std::vector<VoxelExtent> ext(vf.voxels.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      auto& e = ext[static_cast<std::size_t>(vf.point_voxel[i])];
      e.box.extend(pts[i]);
      e.top_above_ground_m = std::max(e.top_above_ground_m, pts[i].z());  // ground at z = 0
    }
    const Segmentation s = segment_planar_voxels(vf, ext, cfg);
    std::size_t k = 0;
    for (std::size_t i = 0; i < n_facet; ++i) {
      const std::int32_t id = s.voxel_segment[static_cast<std::size_t>(vf.point_voxel[i])];
      k += id >= 0 && s.segments[static_cast<std::size_t>(id)].building;
    }
    return static_cast<double>(k) / static_cast<double>(n_facet);
  };
  EXPECT_GE(building_share(facet, facet.size()), 0.8);
  std::vector<Eigen::Vector3f> crown = facet;
  crown.insert(crown.end(), clumps.begin(), clumps.end());
  EXPECT_LE(building_share(crown, facet.size()), 0.05);
  // It is the purity test that rejects it: the facet's voxels stay planar.
  cfg.building_min_purity = 0.0;
  EXPECT_GE(building_share(crown, facet.size()), 0.3);
}

}  // namespace
}  // namespace georeg::filter
