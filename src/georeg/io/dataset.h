#pragma once
// The dataset folder of DESIGN.md §5: what `georeg simulate` writes and
// `georeg run` reads.
//
//   dataset.yaml          DatasetInfo (crs, origin, sensor setup; see describe())
//   scans/NNNNNN.ply      one binary PLY per scan (io/ply.h, lidar frame)
//   scans.csv             index, stamp
//   imu.csv               t, gx, gy, gz, ax, ay, az           (body frame, rad/s, m/s^2)
//   gnss.csv              t, lat, lon, alt, cov_xx, cov_yy, cov_zz, status
//   attitude.csv          t, qw, qx, qy, qz                  (body -> ENU)
//   truth/trajectory.tum  simulated data only: body pose in the world CRS
//   truth/scans.tum       simulated data only: body pose at each scan stamp
//   truth/model/          simulated data only: CityGML / DEM / ALS files
//
// t is seconds on one clock for all sensors. Validation on reading (each an
// InputError naming the file, line and column): missing required file, missing
// column, non-numeric or NaN/inf value, time going backwards, duplicate stamp,
// unknown GNSS status, negative covariance, non-unit attitude quaternion.
// The only tolerated case: a gnss.csv row with status -1 (no fix) may carry NaN
// lat/lon/alt/covariance; such rows are dropped, counted in
// Dataset::gnss_dropped_no_fix and logged once. imu.csv, gnss.csv and
// attitude.csv are optional (absent = no such sensor; logged), scans.csv is required.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "georeg/sensors/measurements.h"

namespace georeg::io {

/// A rigid transform as written in dataset.yaml: translation [m] and rotation
/// quaternion [qx, qy, qz, qw] (maps child-frame coordinates into the parent).
struct Extrinsic {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d isometry() const;
  static Extrinsic from_isometry(const Eigen::Isometry3d& T);
};
template <class V>
void describe(V& v, Extrinsic& c) {
  v.field("translation", c.translation, "translation [x, y, z] [m]");
  v.field("quaternion_xyzw", c.rotation, "rotation as unit quaternion [qx, qy, qz, qw]");
}

struct LidarInfo {
  std::string model = "OS-0-128";  ///< sensor model name
  int rings = 128;                 ///< vertical channels
  int columns = 1024;              ///< horizontal samples per revolution
  double rate_hz = 10.0;           ///< revolutions per second
  double max_range_m = 100.0;      ///< maximum range [m]
  Extrinsic T_body_lidar;          ///< lidar frame in the body (IMU) frame
};
template <class V>
void describe(V& v, LidarInfo& c) {
  v.field("model", c.model, "LiDAR model name (e.g. OS-0-128, VLP-16)");
  v.field("rings", c.rings, "number of vertical channels").range(1, 1024);
  v.field("columns", c.columns, "horizontal samples per revolution").range(1, 1 << 16);
  v.field("rate_hz", c.rate_hz, "revolutions (scans) per second [Hz]").range(0.1, 1000.0);
  v.field("max_range_m", c.max_range_m, "maximum range [m]").range(0.0, 1e4);
  v.section("T_body_lidar", c.T_body_lidar, "extrinsic: lidar frame in the body (IMU) frame");
}

struct ImuInfo {
  double rate_hz = 200.0;                  ///< sample rate [Hz]
  double gyro_noise_density = 1.7e-4;      ///< [rad/s/sqrt(Hz)]
  double accel_noise_density = 2.0e-3;     ///< [m/s^2/sqrt(Hz)]
  double gyro_random_walk = 2.0e-5;        ///< bias random walk [rad/s^2/sqrt(Hz)]
  double accel_random_walk = 3.0e-3;       ///< bias random walk [m/s^3/sqrt(Hz)]
};
template <class V>
void describe(V& v, ImuInfo& c) {
  v.field("rate_hz", c.rate_hz, "IMU sample rate [Hz]").range(1e-3, 1e5);
  v.field("gyro_noise_density", c.gyro_noise_density, "gyro white noise density [rad/s/sqrt(Hz)]").range(0.0, 1.0);
  v.field("accel_noise_density", c.accel_noise_density, "accelerometer white noise density [m/s^2/sqrt(Hz)]").range(0.0, 10.0);
  v.field("gyro_random_walk", c.gyro_random_walk, "gyro bias random walk [rad/s^2/sqrt(Hz)]").range(0.0, 1.0);
  v.field("accel_random_walk", c.accel_random_walk, "accelerometer bias random walk [m/s^3/sqrt(Hz)]").range(0.0, 10.0);
}

struct GnssInfo {
  double rate_hz = 10.0;                               ///< fix rate [Hz]
  Eigen::Vector3d lever_arm_m = Eigen::Vector3d::Zero();  ///< antenna phase centre in the body frame [m]
};
template <class V>
void describe(V& v, GnssInfo& c) {
  v.field("rate_hz", c.rate_hz, "GNSS fix rate [Hz]").range(1e-3, 1e4);
  v.field("lever_arm_m", c.lever_arm_m, "antenna phase centre in the body frame [x, y, z] [m]").range(-100.0, 100.0);
}

struct AttitudeInfo {
  double rate_hz = 50.0;          ///< sample rate [Hz]
  bool has_magnetometer = true;   ///< false: the yaw of attitude.csv is arbitrary ([P] III-C yaw search)
};
template <class V>
void describe(V& v, AttitudeInfo& c) {
  v.field("rate_hz", c.rate_hz, "attitude (AHRS) sample rate [Hz]").range(1e-3, 1e5);
  v.field("has_magnetometer", c.has_magnetometer,
          "AHRS with magnetometer; false = yaw arbitrary, the grid search also searches yaw ([P] III-C)");
}

/// Contents of dataset.yaml.
struct DatasetInfo {
  int format_version = 1;                           ///< dataset folder format version
  std::string crs = "EPSG:25832";                   ///< world CRS (any form geo::parse_srs_name accepts)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(); ///< map frame origin in the world CRS [m]
  std::string description;                          ///< free text (scenario, source, licence)
  LidarInfo lidar;
  ImuInfo imu;
  GnssInfo gnss;
  AttitudeInfo attitude;
};
template <class V>
void describe(V& v, DatasetInfo& c) {
  v.field("format_version", c.format_version, "dataset folder format version").range(1, 1);
  v.field("crs", c.crs, "world CRS, e.g. EPSG:25832 (ETRS89 / UTM 32N)").required();
  v.field("origin", c.origin, "map frame origin in the world CRS [x, y, z] [m] (map = world - origin)").required();
  v.field("description", c.description, "free-form description");
  v.section("lidar", c.lidar, "LiDAR");
  v.section("imu", c.imu, "IMU (body frame)");
  v.section("gnss", c.gnss, "GNSS receiver");
  v.section("attitude", c.attitude, "attitude source (AHRS)");
}

/// One row of scans.csv.
struct ScanEntry {
  std::size_t index = 0;  ///< file scans/NNNNNN.ply (6 digits, zero-padded)
  double stamp = 0.0;     ///< scan start time [s]
};

/// An opened dataset folder: metadata and CSVs read eagerly, scans lazily.
struct Dataset {
  std::string dir;
  DatasetInfo info;
  std::vector<ScanEntry> scans;                    ///< strictly increasing index and stamp
  std::vector<sensors::ImuSample> imu;             ///< strictly increasing t
  std::vector<sensors::GnssFix> gnss;              ///< strictly increasing t
  std::vector<sensors::AttitudeSample> attitude;   ///< strictly increasing t
  std::optional<sensors::Trajectory> truth_trajectory;  ///< truth/trajectory.tum if present
  std::optional<sensors::Trajectory> truth_scans;       ///< truth/scans.tum if present
  std::size_t gnss_dropped_no_fix = 0;             ///< no-fix rows with NaN values (dropped)

  std::size_t num_scans() const { return scans.size(); }
  /// Path of scan i's PLY file.
  std::string scan_path(std::size_t i) const;
  /// Reads scans[i] (index, stamp, cloud in the lidar frame). Throws
  /// std::out_of_range for a bad i, InputError for a missing / malformed file.
  sensors::Scan load_scan(std::size_t i) const;
  /// truth/model/ if it exists, else "".
  std::string truth_model_dir() const;
};

/// Opens and validates a dataset folder (see the header comment).
Dataset open_dataset(const std::string& dir);

/// File name of a scan: "000042.ply".
std::string scan_file_name(std::size_t index);

/// Writes a dataset folder. Streaming: scans are written one by one, IMU /
/// GNSS / attitude rows can be appended one by one or in bulk. Each writer
/// checks what the reader would check (increasing time, finite values) and
/// throws std::invalid_argument otherwise. Files are flushed by close() (or
/// the destructor, which swallows errors: call close() to see them).
class DatasetWriter {
 public:
  /// Creates `dir` (and scans/), writes dataset.yaml. An existing dataset.yaml
  /// in `dir` is overwritten; other files there are left alone.
  DatasetWriter(const std::string& dir, const DatasetInfo& info);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  /// Rewrites dataset.yaml.
  void write_info(const DatasetInfo& info);
  /// Writes scans/<scan.index>.ply and a scans.csv row. Index and stamp must
  /// increase strictly.
  void append_scan(const sensors::Scan& scan);
  void append_imu(const sensors::ImuSample& s);
  void append_gnss(const sensors::GnssFix& f);
  void append_attitude(const sensors::AttitudeSample& a);
  void write_imu(const std::vector<sensors::ImuSample>& samples);
  void write_gnss(const std::vector<sensors::GnssFix>& fixes);
  void write_attitude(const std::vector<sensors::AttitudeSample>& samples);
  void write_truth_trajectory(const sensors::Trajectory& body_in_world);
  void write_truth_scans(const sensors::Trajectory& body_in_world_at_scans);
  /// Creates truth/model/ and returns its path (for the model writers).
  std::string truth_model_dir();
  const std::string& dir() const;
  /// Flushes and closes all CSV files.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace georeg::io
