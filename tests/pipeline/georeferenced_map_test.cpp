// The georeferenced map: scans placed with the optimised poses, one point per
// voxel over the whole flight, labels kept, range crop, scans without a pose.
#include "common/temp_dir.h"
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "georeg/pipeline/georeferenced_map.h"

namespace georeg::pipeline {
namespace {

namespace fs = std::filesystem;

sensors::StampedPose pose(double t, const Eigen::Vector3d& p, double yaw = 0.0) {
  sensors::StampedPose s;
  s.t = t;
  s.p = p;
  s.q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return s;
}

/// Three scans of the same world wall x = 10 (map frame), y in [0, 2), z in
/// [0, 2), 0.05 m grid, seen from body poses at x = 0, 1, 2 (identity
/// extrinsic, no per-point time). Scan 1 is unlabelled, the others say building.
struct MapFixture {
  fs::path dir = georeg::testing::test_temp_dir() / "data";
  sensors::Trajectory poses{pose(0.0, {0, 0, 0}), pose(0.1, {1, 0, 0}), pose(0.2, {2, 0, 0})};
  MapFixture() {
    fs::remove_all(dir);
    io::DatasetInfo info;
    io::DatasetWriter w(dir.string(), info);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      sensors::Scan s;
      s.index = i;
      s.stamp = poses[i].t;
      for (int a = 0; a < 40; ++a)
        for (int b = 0; b < 40; ++b) {
          const Eigen::Vector3d world(10.0, 0.025 + 0.05 * a, 0.025 + 0.05 * b);
          s.cloud.xyz.push_back((world - poses[i].p).cast<float>());
        }
      s.cloud.xyz.push_back(Eigen::Vector3f(200.0f, 0.0f, 0.0f));  // beyond max_range_m
      s.cloud.xyz.push_back(Eigen::Vector3f(0.1f, 0.0f, 0.0f));    // closer than min_range_m
      if (i != 1) s.cloud.label.assign(s.cloud.xyz.size(), static_cast<std::uint8_t>(sensors::Label::kBuilding));
      w.append_scan(s);
    }
    w.close();
  }
  ~MapFixture() { fs::remove_all(dir); }
};

TEST(GeoreferencedMap, ScansLandOnTheWorldWallOncePerVoxelWithTheirLabels) {
  MapFixture f;
  const io::Dataset ds = io::open_dataset(f.dir.string());
  MapConfig cfg;
  cfg.scan_stride = 1;
  cfg.voxel_m = 0.1;
  MapStats st;
  const sensors::PointCloud map = build_georeferenced_map(ds, f.poses, cfg, &st);
  EXPECT_EQ(st.scans_used, 3u);
  EXPECT_EQ(st.points_cropped, 6u);
  EXPECT_EQ(st.labelled_by_classifier, 1u);
  // 2 m x 2 m of wall in 0.1 m voxels: 20 x 20 voxels, whatever scan filled them.
  EXPECT_EQ(map.size(), 400u);
  EXPECT_EQ(st.points_out, map.size());
  ASSERT_EQ(map.label.size(), map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    EXPECT_NEAR(map.xyz[i].x(), 10.0f, 1e-4f);
    // The first scan (labelled building) fills every voxel first.
    EXPECT_EQ(map.label[i], static_cast<std::uint8_t>(sensors::Label::kBuilding));
  }
}

TEST(GeoreferencedMap, StrideRotationAndScansWithoutAPose) {
  MapFixture f;
  const io::Dataset ds = io::open_dataset(f.dir.string());
  MapConfig cfg;
  cfg.voxel_m = 0.1;
  cfg.scan_stride = 2;  // scans 0 and 2
  sensors::Trajectory poses = f.poses;
  poses.erase(poses.begin() + 2);  // scan 2 has no pose
  MapStats st;
  const sensors::PointCloud map = build_georeferenced_map(ds, poses, cfg, &st);
  EXPECT_EQ(st.scans_used, 1u);
  EXPECT_EQ(st.scans_without_pose, 1u);
  EXPECT_EQ(map.size(), 400u);
  // A yawed pose rotates the points about the body origin.
  poses = f.poses;
  poses[0] = pose(0.0, {0, 0, 0}, M_PI / 2);
  cfg.scan_stride = 3;  // scan 0 only
  const sensors::PointCloud rot = build_georeferenced_map(ds, poses, cfg);
  ASSERT_FALSE(rot.empty());
  for (const auto& p : rot.xyz) EXPECT_NEAR(p.y(), 10.0f, 1e-4f);  // x axis -> y axis
  cfg.voxel_m = 0.0;
  EXPECT_THROW(build_georeferenced_map(ds, poses, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace georeg::pipeline
