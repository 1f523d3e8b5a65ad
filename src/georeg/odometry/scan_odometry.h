#pragma once
// What the odometry outputs per scan: the pose, its constraint to the
// previous keyframe ([P] III-E d_o) and the IMU preintegration to the
// previous scan ([P] III-E e_Δ), for the pose graph.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <string>

#include "georeg/sensors/imu_preintegration.h"
#include "georeg/sensors/point_cloud.h"
#include "georeg/surfel/types.h"

namespace georeg::odometry {

struct ScanOdometry {
  std::size_t index = 0;  ///< Scan::index
  double stamp = 0.0;     ///< scan stamp [s] = the instant of every pose below (sweep start)
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();  ///< body pose in the odom frame
  Eigen::Vector3d v_odom = Eigen::Vector3d::Zero();               ///< velocity estimate [m/s] (odom)

  bool keyframe = false;  ///< this scan became a keyframe (after T_o was computed)
  std::size_t keyframe_id = 0;  ///< its keyframe id (when keyframe)

  /// [P] III-E d_o: T_o = T_odom_kf⁻¹ T_odom_body to the previous keyframe
  /// (the last keyframe before this scan). Absent for the very first scan.
  bool has_T_o = false;
  std::size_t ref_keyframe_id = 0;       ///< id of that keyframe
  std::size_t ref_scan_index = 0;        ///< its Scan::index
  double ref_stamp = 0.0;                ///< its stamp t_k [s]
  Eigen::Isometry3d T_o = Eigen::Isometry3d::Identity();
  surfel::Matrix6d cov_T_o = surfel::Matrix6d::Identity();  ///< [ρ; φ], right perturbation (relative_covariance.h)

  /// [P] III-E e_Δ: IMU preintegration from the previous output scan's stamp
  /// to this stamp, at the bias estimates then (absent for the first scan or without IMU).
  std::optional<sensors::ImuPreintegration> imu;
  double imu_t0 = 0.0;                   ///< start of that window [s]
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   ///< bias estimate used [rad/s]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  ///< [m/s²]

  // Diagnostics.
  std::size_t points_raw = 0;         ///< points in the raw scan
  std::size_t points_non_finite = 0;  ///< NaN / Inf points dropped
  std::size_t points_cropped = 0;     ///< out of [min_range, max_range]
  std::size_t points_registered = 0;  ///< after the registration voxel filter
  std::size_t time_outside = 0;       ///< points whose time lay outside the deskew motion (clamped)
  int iterations = 0;                 ///< registration iterations (all levels)
  std::size_t associations = 0;
  bool registered = false;            ///< false: first scan, external pose, or the prediction was kept
  bool registration_rejected = false; ///< registration failed or jumped too far: IMU prediction kept
  double correction_m = 0.0;          ///< |registered − predicted| translation [m]
  double correction_deg = 0.0;        ///< ... rotation [deg]
  double seconds = 0.0;               ///< processing wall time of this scan [s]
};

/// A processed scan: the odometry output and the cleaned, deskewed points
/// (body frame at the stamp; labels, rings, ... kept) for the local maps.
enum class SkipReason { kNone, kEmpty, kOutsideImu, kNoPose };
const char* skip_reason_name(SkipReason r);

struct ProcessedScan {
  bool skipped = false;
  SkipReason reason = SkipReason::kNone;
  std::string skip_reason;   ///< why (empty scan, outside the IMU / external trajectory span)
  ScanOdometry odom;
  sensors::PointCloud points_body;
};

}  // namespace georeg::odometry
