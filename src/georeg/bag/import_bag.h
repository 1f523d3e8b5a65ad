#pragma once
// A ROS1 bag as georeg's input (issue 9): what a bag holds, which topics play
// which role, and the bag written into a dataset folder (io/dataset.h) that
// every stage reads. No roscore, no catkin: Debian's librosbag-storage.
//
// Time (item 4): each message gets the time of config.stamp_source (header =
// sensor stamp, bag = recording time). IMU, GNSS and attitude messages are
// sorted by it; point clouds pass through a reorder window. Per topic, a
// message within duplicate_tolerance_s of the previous one is a duplicate
// (dropped); a message older than the previous one in bag order is out of
// order (sorted in, counted). Both are counted in ImportStats.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "georeg/bag/bag_config.h"
#include "georeg/bag/ros_bag_file.h"
#include "georeg/io/dataset.h"

namespace georeg::bag {

/// The topic chosen for one role and why.
struct RoleChoice {
  std::string role;     ///< "lidar", "imu", "gnss", "attitude", "height"
  std::string topic;    ///< empty = none
  std::string reason;   ///< "configured", "only sensor_msgs/Imu topic", ...
};

/// What `georeg bag-info` prints.
struct BagInspection {
  std::string path;
  std::size_t file_size = 0;
  std::vector<BagTopic> topics;
  std::vector<RoleChoice> roles;  ///< lidar, imu, gnss, attitude, height
  bool attitude_from_imu = false; ///< attitude from the Imu messages' orientation
  std::vector<std::string> notes; ///< unused topics, empty topics, ...
  const RoleChoice& role(const std::string& name) const;
};

/// Opens the bag and picks the topics. Errors (InputError naming the bag):
/// not a bag / truncated / unindexed; a configured topic that is missing, has
/// no messages or the wrong type; no point-cloud topic at all.
BagInspection inspect_bag(const std::string& path, const BagConfig& config);

/// Human-readable inspection (topics, types, counts, rates, roles).
std::string bag_info_text(const BagInspection& inspection);

/// Counts of an import.
struct ImportStats {
  std::size_t scans = 0, imu = 0, gnss = 0, attitude = 0;
  std::size_t points = 0;
  std::size_t dropped_non_finite_points = 0;  ///< NaN / inf coordinates or times
  std::size_t dropped_no_return_points = 0;   ///< (0, 0, 0) points
  std::size_t scans_time_from_azimuth = 0;    ///< clouds without a time field (missing_time = azimuth)
  std::size_t empty_scans = 0;                ///< clouds with no valid point (skipped)
  std::size_t duplicates = 0;                 ///< messages dropped as duplicates (all roles)
  std::size_t out_of_order = 0;               ///< messages whose stamp went backwards in bag order (sorted in)
  std::size_t late_scans = 0;                 ///< clouds older than the reorder window (dropped)
  std::size_t gnss_no_fix = 0;                ///< NavSatFix with status NO_FIX (kept, status -1)
  std::size_t bytes = 0;                      ///< bag file size
  double seconds = 0.0;                       ///< wall time of the import
  std::string crs;                            ///< world CRS of the dataset written
};
std::string import_stats_text(const ImportStats& s);

/// Reads the bag into the dataset folder `out_dir`. `info` gives CRS, origin
/// and sensor setup (a dataset.yaml, e.g. the one `georeg simulate` wrote);
/// without it the CRS is the UTM zone of the first GNSS fix (ETRS89 in
/// Europe, WGS 84 elsewhere), the origin that fix rounded, the rates measured
/// and the extrinsics identity (logged as warnings).
ImportStats import_bag(const std::string& path, const std::string& out_dir, const BagConfig& config,
                       const std::optional<io::DatasetInfo>& info, bool quiet = false);

/// The topic names `write_dataset_bag` uses (the UAV of [P]: Ouster driver,
/// DJI SDK).
struct BagWriteTopics {
  std::string lidar = "/os_cloud_node/points";
  std::string imu = "/dji_sdk/imu";
  std::string gnss = "/dji_sdk/gps_position";
  std::string attitude = "/dji_sdk/attitude";
};

/// Writes a dataset folder as a ROS1 bag: PointCloud2 in the Ouster layout
/// (+ label), Imu (no orientation), NavSatFix (diagonal covariance),
/// QuaternionStamped attitude; bag time = header stamp (at least 1 ns: the
/// bag's queries start there). Returns the bytes written.
std::size_t write_dataset_bag(const io::Dataset& dataset, const std::string& path, const BagWriteTopics& topics = {},
                              bool quiet = false);

/// "EPSG:258zz" (ETRS89 / UTM, zones 28-38 in Europe) or "EPSG:326zz" /
/// "EPSG:327zz" (WGS 84 / UTM north / south) for a position.
std::string utm_crs_for(double lat_deg, double lon_deg);

}  // namespace georeg::bag
