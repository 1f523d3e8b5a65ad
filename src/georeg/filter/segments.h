#pragma once
// Region growing of planar voxels into segments (union-find over the 26
// neighbours, joined when normals and planes agree) and the size test that
// tells buildings (walls, roofs: big, reaching high) from small isolated
// clutter (people, cars, poles, fences).
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "georeg/filter/filter_config.h"
#include "georeg/filter/voxel_features.h"

namespace georeg::filter {

struct Segment {
  std::int32_t voxels = 0;
  std::int32_t points = 0;
  Eigen::AlignedBox3f box;              ///< of the segment's points
  float top_above_ground_m = -1e30f;    ///< highest point above the local ground
  float thickness_m = 0.f;              ///< sqrt(l0) of all its points: one plane, or a curved surface (canopy)?
  float purity = 0.f;                   ///< its points / points of the 3x3x3 blocks around its voxels
  bool building = false;                ///< passes the building_min_* tests
};

struct Segmentation {
  std::vector<std::int32_t> voxel_segment;  ///< segment of each voxel, -1 for non-planar voxels
  std::vector<Segment> segments;            ///< numbered in order of their first voxel
};

/// Per-voxel summary of its own points that the segment tests need.
struct VoxelExtent {
  Eigen::AlignedBox3f box;
  float top_above_ground_m = -1e30f;
};

/// Segments of the planar voxels (moments of vf's voxels) of `vf`; `extent` has one entry per voxel.
Segmentation segment_planar_voxels(const VoxelFeatures& vf, const std::vector<VoxelExtent>& extent,
                                   const GeometricConfig& config);

}  // namespace georeg::filter
