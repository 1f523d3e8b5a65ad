#pragma once
// Voxel downsampling (KISS-ICP style): one point per occupied voxel, the
// first one in input order, so the result is deterministic and every kept
// point is a real measurement (no averaging across surfaces).
#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace georeg::odometry {

/// Indices of the kept points (ascending), one per voxel of edge `voxel_m`
/// (> 0). Non-finite points are never kept. voxel_m <= 0 keeps every finite point.
std::vector<std::size_t> voxel_downsample_indices(const std::vector<Eigen::Vector3f>& points,
                                                  double voxel_m);

/// The kept points themselves.
std::vector<Eigen::Vector3f> voxel_downsample(const std::vector<Eigen::Vector3f>& points,
                                              double voxel_m);

}  // namespace georeg::odometry
