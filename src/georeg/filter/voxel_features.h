#pragma once
// Local planarity and normal direction per voxel: the covariance of the points
// in a block of neighbouring voxels (voxel hash instead of kNN, so one scan of
// 1024x128 points costs a few milliseconds).
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "georeg/filter/filter_config.h"
#include "georeg/filter/voxel_hash.h"

namespace georeg::filter {

/// First and second moments of a set of points: n, sum p, sum p p^T (upper
/// triangle), in double relative to VoxelFeatures::reference (so map-frame
/// coordinates lose no precision and neighbourhoods are plain sums).
struct Moments {
  double n = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  std::array<double, 6> ss{};  ///< xx xy xz yy yz zz
  void add(const Eigen::Vector3d& p);
  void add(const Moments& o);
  /// Covariance (n >= 1).
  Eigen::Matrix3d covariance() const;
};

struct Voxel {
  Eigen::Vector3i coord = Eigen::Vector3i::Zero();   ///< integer voxel coordinates
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();    ///< centroid of the voxel's own points
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ(); ///< neighbourhood normal (eigenvector of l0), n.z >= 0
  std::int32_t points = 0;                           ///< own points
  std::int32_t neighbourhood_points = 0;             ///< points in the neighbourhood block
  float thickness_m = 0.f;      ///< sqrt(l0)
  float thickness_ratio = 1.f;  ///< sqrt(l0 / l1)
  float width_ratio = 0.f;      ///< sqrt(l1 / l2)
  bool planar = false;          ///< passes the three planarity thresholds of GeometricConfig
  Moments moments;              ///< of the voxel's own points
};

struct VoxelFeatures {
  static constexpr int kNeighbours = 27;   ///< 3x3x3 block
  float voxel_size_m = 0.f;
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  ///< origin of the Moments
  VoxelHash hash;
  std::vector<Voxel> voxels;               ///< in hash index order
  std::vector<std::int32_t> point_voxel;   ///< voxel of each point, VoxelHash::kNone for skipped points
  /// Occupied voxels of each voxel's 3x3x3 block (itself included), kNeighbours
  /// entries per voxel, VoxelHash::kNone for empty ones.
  std::vector<std::int32_t> block;
};

/// Voxels of the points with valid[i] != 0 and their neighbourhood features.
/// Points whose voxel coordinates overflow the key are skipped (point_voxel =
/// kNone) and counted in *out_of_range. The per-voxel eigen decompositions run
/// in parallel (TBB); the result does not depend on the thread count.
VoxelFeatures compute_voxel_features(const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<std::uint8_t>& valid, const GeometricConfig& config,
                                     std::size_t* out_of_range);

/// Calls f(neighbour_voxel_index) for every occupied voxel within `radius`
/// voxels (Chebyshev) of voxel v, v itself included.
template <class F>
void for_each_neighbour(const VoxelFeatures& vf, std::size_t v, int radius, F&& f) {
  if (radius == 1) {
    const std::int32_t* b = vf.block.data() + v * VoxelFeatures::kNeighbours;
    for (int k = 0; k < VoxelFeatures::kNeighbours; ++k)
      if (b[k] != VoxelHash::kNone) f(static_cast<std::size_t>(b[k]));
    return;
  }
  const Eigen::Vector3i c = vf.voxels[v].coord;
  for (int dx = -radius; dx <= radius; ++dx)
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dz = -radius; dz <= radius; ++dz) {
        const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
        if (!voxel_coord_in_range(n)) continue;
        const std::int32_t j = vf.hash.find(voxel_key(n));
        if (j != VoxelHash::kNone) f(static_cast<std::size_t>(j));
      }
}

}  // namespace georeg::filter
