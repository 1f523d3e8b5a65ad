#pragma once
// Odometry over a whole dataset folder (io/dataset.h): the built-in
// LiDAR-inertial odometry or external TUM poses, local maps, counted skips.
//
// Scans are read lazily, the next one in the background while the current one
// is processed. Skips (counted, the first few logged): scans empty after
// clean-up, scans outside the IMU's (or the external trajectory's) span.
// Errors (InputError): no IMU for the built-in odometry, IMU gaps, malformed
// scan files, stamps out of order; errors of source "imu" are re-labelled
// with the dataset's imu.csv path and the scan being processed.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "georeg/io/dataset.h"
#include "georeg/odometry/external_odometry.h"
#include "georeg/odometry/lidar_odometry.h"
#include "georeg/odometry/local_map.h"
#include "georeg/odometry/scan_odometry.h"

namespace georeg::odometry {

/// Everything `georeg odometry --config FILE.yaml` reads.
struct OdometryRunConfig {
  OdometryConfig odometry;
  LocalMapConfig local_maps;
  ExternalOdometryConfig external;
};
template <class V>
void describe(V& v, OdometryRunConfig& c) {
  v.section("odometry", c.odometry, "built-in LiDAR-inertial odometry ([P] III-B, MARS)");
  v.section("local_maps", c.local_maps, "local maps W for the georeferencing ([P] III-B)");
  v.section("external", c.external, "external odometry from a TUM file (--odometry-tum)");
}

struct RunOptions {
  std::string external_tum;     ///< TUM file of body poses in an odom frame; "" = built-in odometry
  bool quiet = false;           ///< no progress line
  std::size_t max_scans = 0;    ///< process only the first N scans (0 = all)
  bool prefetch = true;         ///< read the next scan in the background
  bool local_maps = true;       ///< build local maps
};

struct RunCallbacks {
  std::function<void(const ScanOdometry&)> on_scan;    ///< every processed (not skipped) scan, in order
  std::function<void(LocalMap&&)> on_local_map;        ///< every closed local map, in order
};

struct RunSummary {
  std::string mode;                     ///< "lidar-inertial" or "external <file>"
  std::size_t scans = 0;                ///< scans looked at
  std::size_t processed = 0;
  std::size_t skipped_empty = 0, skipped_outside_imu = 0, skipped_no_pose = 0;
  std::size_t points_raw = 0, points_non_finite = 0, points_cropped = 0, points_time_outside = 0;
  std::size_t keyframes = 0;
  std::size_t registration_rejected = 0;
  std::size_t local_maps = 0, local_maps_dropped = 0;
  double path_length_m = 0.0;           ///< odometry path length [m]
  double seconds = 0.0;                 ///< wall time of the whole run [s]
  std::vector<double> scan_seconds;     ///< odometry time per processed scan (without reading) [s]
  double median_scan_ms = 0.0;
  double scans_per_second = 0.0;        ///< processed / wall time (reading and local maps included)
};

RunSummary run_odometry(const io::Dataset& dataset, const OdometryRunConfig& config, const RunOptions& options,
                        const RunCallbacks& callbacks = {});

/// Median of a list (0 when empty).
double median(std::vector<double> values);

}  // namespace georeg::odometry
