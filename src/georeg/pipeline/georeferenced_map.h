#pragma once
// The georeferenced point-cloud map (DESIGN.md §1, last box): every
// scan_stride-th scan, deskewed with the optimised trajectory (constant
// velocity between the body poses at consecutive scan stamps), placed with
// T(t) = T_a T_X(t) in the map frame, range-cropped, and voxel-downsampled
// over the whole flight (one point per voxel, the first measured, so every
// map point is a real measurement and the result is deterministic).
// Labels are kept: the scan's own per-point labels when it has them, else the
// geometric classifier of the filter module (ground / building / other).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "georeg/filter/filter_config.h"
#include "georeg/io/dataset.h"
#include "georeg/sensors/measurements.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::pipeline {

struct MapConfig {
  double voxel_m = 0.2;          ///< voxel edge of the output map [m] (one point per voxel)
  std::size_t scan_stride = 5;   ///< use every n-th scan (1 = all; a 360° LiDAR sees each surface in many scans)
  double min_range_m = 1.0;      ///< drop points closer to the sensor (the UAV itself) [m]
  double max_range_m = 80.0;     ///< drop points further away (sparse, least accurate) [m]
  bool classify_unlabelled = true;  ///< label scans without labels with the geometric classifier
  filter::FilterConfig filter;   ///< classifier settings for unlabelled scans (mode is forced to geometric)
};
template <class V>
void describe(V& v, MapConfig& c) {
  v.field("voxel_m", c.voxel_m, "voxel edge of map.las / map.ply: one point per voxel [m]").range(1e-3, 100.0);
  v.field("scan_stride", c.scan_stride, "use every n-th scan for the map (1 = all)").range(1, 100000);
  v.field("min_range_m", c.min_range_m, "drop map points closer to the sensor [m]").range(0.0, 1e4);
  v.field("max_range_m", c.max_range_m, "drop map points further from the sensor [m]").range(0.0, 1e4);
  v.field("classify_unlabelled", c.classify_unlabelled,
          "label scans that carry no labels with the geometric classifier (else label 0 unknown)");
  v.section("filter", c.filter, "geometric classifier for unlabelled scans");
}

struct MapStats {
  std::size_t scans_used = 0, scans_without_pose = 0;
  std::size_t points_in = 0, points_cropped = 0, points_non_finite = 0;
  std::size_t points_out = 0;
  std::size_t labelled_by_classifier = 0;   ///< scans labelled geometrically
  double seconds = 0.0;
};

/// Builds the map (map frame). `poses`: body poses in the map frame at the
/// scan stamps (ascending, as trajectory.tum minus the origin); scans whose
/// stamp has no pose are skipped and counted. Throws InputError for
/// malformed scan files and std::invalid_argument for a bad config.
/// `sensor_origins` (optional) receives, per map point, the LiDAR position
/// (map frame) of the scan it came from, at the scan's stamp.
sensors::PointCloud build_georeferenced_map(const io::Dataset& dataset, const sensors::Trajectory& poses,
                                            const MapConfig& config, MapStats* stats = nullptr,
                                            const std::function<void(std::size_t done, std::size_t total)>& progress = {},
                                            std::vector<Eigen::Vector3f>* sensor_origins = nullptr);

}  // namespace georeg::pipeline
