#pragma once
// Local maps W ([P] III-B): "Filtered single scans P are very sparse and more
// difficult to register. Thus, aggregating multiple scans into local maps W
// creates more complete surfel maps. As measurements from the same position
// are redundant, the UAV needs to move more than τ since the last
// accumulated scan."
//
//   - a scan's ground + building points (label_filter.h), deskewed, in the
//     odom frame, are added only when the body moved more than τ since the
//     last added scan (the first scan offered to a new local map is always added)
//   - a local map closes once the path flown since its first scan reaches
//     max_path_length_m or its time span reaches max_duration_s (defaults
//     15 m / 10 s, DESIGN.md §4); the next scan starts the next one
//   - reference time t_ref = stamp of the middle added scan; T_odom_body_ref
//     is the odometry pose there (the grid search georeferences this pose)
//   - kept: per scan the LiDAR origin and points (odom frame, float, voxel
//     filtered: the plausibility score ray-traces from them), the ground
//     points separately (the initial height uses them), and the surfel map of
//     all kept points, finalized, with the MODEL's level sizes (surfels config
//     must equal the model's so both share levels for registration)
// This is what georef::LocalMapInput needs (surfels, ScanRays = origin +
// points, centre); the pipeline converts (odometry does not depend on georef).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <vector>

#include "georeg/sensors/point_cloud.h"
#include "georeg/surfel/surfel_map.h"

namespace georeg::odometry {

struct LocalMapConfig {
  double tau_m = 0.5;                 ///< τ: add a scan only after moving more than this [m] ([P] III-B)
  double max_path_length_m = 15.0;    ///< close after this much path since the first scan [m]
  double max_duration_s = 10.0;       ///< ... or after this long [s]
  double points_voxel_m = 0.1;        ///< voxel filter of each added scan's points [m] (0 = all)
  std::size_t min_scans = 1;          ///< a closing map with fewer scans is dropped (counted)
  surfel::SurfelMapConfig surfels;    ///< must match the model's surfel levels
};
template <class V>
void describe(V& v, LocalMapConfig& c) {
  v.field("tau_m", c.tau_m, "tau: add a scan only after moving more than this since the last added one [m] ([P] III-B)")
      .range(0.0, 1e6);
  v.field("max_path_length_m", c.max_path_length_m, "a local map closes after this much path [m]").range(0.0, 1e9);
  v.field("max_duration_s", c.max_duration_s, "... or after this long [s]").range(0.0, 1e9);
  v.field("points_voxel_m", c.points_voxel_m, "voxel filter of each added scan's points [m] (0 = keep all)")
      .range(0.0, 100.0);
  v.field("min_scans", c.min_scans, "local maps with fewer scans are dropped").range(1, 1000000);
  v.section("surfels", c.surfels, "surfel map of the local map (use the model's level sizes)");
}

/// One scan of a local map.
struct LocalMapScan {
  std::size_t index = 0;                                    ///< Scan::index
  double stamp = 0.0;                                       ///< [s]
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d origin_odom = Eigen::Vector3d::Zero();    ///< LiDAR origin at the stamp (odom) [m]
  std::vector<Eigen::Vector3f> points_odom;                 ///< ground + building points (odom) [m]
};

struct LocalMap {
  std::size_t id = 0;
  double t_ref = 0.0, t_begin = 0.0, t_end = 0.0;  ///< reference (middle scan), first and last added stamps [s]
  std::size_t ref_scan_index = 0;                  ///< Scan::index at t_ref
  Eigen::Isometry3d T_odom_body_ref = Eigen::Isometry3d::Identity();
  double path_length_m = 0.0;                      ///< path flown from the first to the last offered scan [m]
  std::size_t scans_offered = 0;                   ///< scans seen while this map was open
  std::vector<LocalMapScan> scans;
  std::vector<Eigen::Vector3f> ground_points_odom; ///< ground-labelled points (odom), empty without labels
  surfel::SurfelMap surfels;                       ///< finalized, odom frame
  Eigen::Vector3d center_odom = Eigen::Vector3d::Zero();  ///< centroid of the kept points

  std::size_t num_points() const;
};

class LocalMapBuilder {
 public:
  explicit LocalMapBuilder(LocalMapConfig config);

  /// Offers one processed scan: points in the body frame at the stamp
  /// (deskewed, labels if any), its odom pose, and the LiDAR origin in the
  /// body frame. Returns the local map this scan closed, if any.
  std::optional<LocalMap> add(std::size_t index, double stamp, const Eigen::Isometry3d& T_odom_body,
                              const sensors::PointCloud& points_body, const Eigen::Vector3d& lidar_origin_body);
  /// Closes the open local map (end of data), if it has scans.
  std::optional<LocalMap> finish();

  std::size_t closed() const { return next_id_; }
  std::size_t dropped() const { return dropped_; }
  const LocalMapConfig& config() const { return config_; }

 private:
  std::optional<LocalMap> close();
  LocalMapConfig config_;
  std::optional<LocalMap> open_;
  bool has_last_pose_ = false, has_last_added_ = false;
  Eigen::Vector3d last_pos_ = Eigen::Vector3d::Zero(), last_added_pos_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_sum_ = Eigen::Vector3d::Zero();
  std::size_t point_count_ = 0, next_id_ = 0, dropped_ = 0;
};

}  // namespace georeg::odometry
