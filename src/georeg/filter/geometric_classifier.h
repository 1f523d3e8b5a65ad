#pragma once
// The geometric classifier for clouds without labels ([P] III-B keeps ground
// and building points; here without a segmentation network):
//   ground    = at most ground_height_m above the local ground (local_ground.h)
//               on a near-horizontal plane (its own voxel's, or a neighbouring
//               one it lies on), or where too sparse for a plane
//   building  = in a big planar segment that reaches building_min_top_m above
//               the local ground (walls, roofs; segments.h), or lying on the
//               plane of such a neighbouring voxel (edges, corners)
//   clutter   = everything else: rough / scattered (vegetation), small
//               isolated segments (people, cars, poles, fences), linear, sparse.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "georeg/filter/filter_config.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::filter {

/// Per-point class of `points` (z up): Label::kGround, kBuilding or kOther
/// (clutter), kUnknown where valid[i] == 0 or where the point lies beyond the
/// voxel key range (+-2^20 voxels; counted in *out_of_range). Fills the
/// geometric fields of *stats (voxels, planar_voxels, segments,
/// building_segments) when not null.
std::vector<sensors::Label> classify_points(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<std::uint8_t>& valid, const GeometricConfig& config,
                                            FilterStats* stats, std::size_t* out_of_range);

}  // namespace georeg::filter
