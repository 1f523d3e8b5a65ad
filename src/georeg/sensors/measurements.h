#pragma once
// Sensor measurements on one clock: t is seconds on the dataset's common clock.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "georeg/sensors/point_cloud.h"

namespace georeg::sensors {

/// One LiDAR sweep. Point i was measured at stamp + cloud.time_s[i].
struct Scan {
  std::size_t index = 0;     ///< running number in the dataset
  double stamp = 0.0;        ///< time of the scan start [s]
  PointCloud cloud;          ///< points in the `frame` frame
  std::string frame = "lidar";
};

/// One IMU sample in the body (IMU) frame.
struct ImuSample {
  double t = 0.0;                                    ///< [s]
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< angular rate [rad/s]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< specific force [m/s^2] (gravity included)
};

/// GNSS receiver status as in sensor_msgs/NavSatStatus.
enum class GnssStatus : std::int8_t { kNoFix = -1, kFix = 0, kSbas = 1, kGbas = 2 };

/// One GNSS fix: geodetic WGS84/ETRS89 (EPSG:4979) with the receiver's covariance.
struct GnssFix {
  double t = 0.0;           ///< [s]
  double lat_deg = 0.0;     ///< latitude [deg]
  double lon_deg = 0.0;     ///< longitude [deg]
  double alt_m = 0.0;       ///< ellipsoidal height [m]
  Eigen::Vector3d cov_m2 = Eigen::Vector3d::Ones();  ///< reported variance east, north, up [m^2]
  GnssStatus status = GnssStatus::kFix;
};

/// Orientation of the body frame in a local east-north-up frame, as an AHRS
/// (IMU + magnetometer) reports it. Without a magnetometer the yaw is arbitrary.
struct AttitudeSample {
  double t = 0.0;                                                ///< [s]
  Eigen::Quaterniond q_enu_body = Eigen::Quaterniond::Identity();  ///< rotation body -> ENU
};

/// A pose at a time: translation [m] and rotation of `child` in `parent`.
struct StampedPose {
  double t = 0.0;  ///< [s]
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};
using Trajectory = std::vector<StampedPose>;

}  // namespace georeg::sensors
