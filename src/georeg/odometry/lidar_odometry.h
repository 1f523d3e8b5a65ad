#pragma once
// LiDAR-inertial odometry ([P] III-B "The LiDAR odometry processes scans to
// obtain local maps and poses"; MARS scan-to-local-map registration).
//
// Per scan, in the gravity-aligned odom frame (gravity.h):
//   1. clean: drop NaN / Inf points (counted), crop by range (scan_preparation.h)
//   2. predict the pose from the IMU: preintegrate from the previous scan with
//      the current bias estimates, NavState predict (imu_prediction.h)
//   3. deskew every point to the body frame at the scan stamp with the IMU
//      motion at the predicted velocity and gravity direction (deskew.h)
//   4. voxel-filter (registration_voxel_m, 0.75 m) and register the points against
//      the surfel map of the last K keyframes, starting at the prediction
//      (surfel::register_points_to_surfels, coarse to fine; a level where
//      fewer than min_association_ratio of the points associate is skipped:
//      sparse keyframes fill a fine level only in patches); a registration
//      that fails or moves the pose more than max_correction_* away from the
//      prediction is rejected and the prediction kept (counted)
//   5. velocity at the stamp from the registered poses over the last
//      velocity_window_scans scans and the IMU (velocity_from_poses), and a
//      low-gain gyro bias update from the rotation residual
//   6. T_o to the previous keyframe with its covariance (relative_covariance.h);
//      a new keyframe when moved ≥ 1 m or turned ≥ 5° (keyframe_map.h)
// The accelerometer bias is not estimated (kept at accel_bias_init).
// The first scan defines the odom origin; its keyframe is deskewed again once
// a full velocity window has given its velocity (the UAV may already be moving).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <deque>
#include <optional>
#include <vector>

#include "georeg/odometry/gravity.h"
#include "georeg/odometry/imu_prediction.h"
#include "georeg/odometry/keyframe_map.h"
#include "georeg/odometry/relative_covariance.h"
#include "georeg/odometry/scan_odometry.h"
#include "georeg/odometry/scan_preparation.h"
#include "georeg/sensors/imu_preintegration.h"
#include "georeg/sensors/measurements.h"
#include "georeg/surfel/registration.h"

namespace georeg::odometry {

/// Registration defaults for scan-to-keyframe-map odometry (inline: an
/// out-of-line factory in a default member initialiser makes GCC 12 -O3 warn
/// "maybe-uninitialized" about every temporary OdometryConfig{}).
/// Scan-to-keyframe-map registration: hard association (the most likely of the
/// 2×2×2 nearest model cells) instead of MARS' soft mixture over 27 cells. The
/// IMU prediction starts within centimetres, so one candidate is enough: on 300
/// campus scans 2.4× less time per scan (65 → 25 ms median, 1024×128) with the
/// same drift (ATE 0.0054 % vs 0.0056 % of the path).
inline surfel::RegistrationConfig default_odometry_registration() {
  surfel::RegistrationConfig c;
  c.min_associations = 50;
  c.association = surfel::hard_nearest_cells();
  return c;
}

struct OdometryConfig {
  ScanPreparationConfig scan;
  bool deskew = true;                  ///< motion-compensate scans with the IMU
  double registration_voxel_m = 0.75;  ///< scan points voxel-filtered to this for registration [m] (0.5: 2.5x the CPU, same drift)
  KeyframeConfig keyframes;
  surfel::RegistrationConfig registration = default_odometry_registration();
  /// A keyframe-map level is used only when at least this fraction of the
  /// registration points find a surfel there (registration.min_associations
  /// is raised to it per scan): a fine level that holds surfels only where
  /// two keyframes overlap densely is partial and drags the pose.
  double min_association_ratio = 0.5;
  GravityInitConfig init;
  sensors::PreintegrationOptions preintegration;
  int velocity_window_scans = 5;       ///< velocity from the registered poses this many scans back
  bool estimate_gyro_bias = true;      ///< update the gyro bias from the rotation residual
  double gyro_bias_gain = 0.1;         ///< fraction of the measured bias correction applied per scan
  double max_gyro_bias = 0.1;          ///< |bg| is clamped to this [rad/s]
  Eigen::Vector3d gyro_bias_init = Eigen::Vector3d::Zero();   ///< [rad/s]
  Eigen::Vector3d accel_bias_init = Eigen::Vector3d::Zero();  ///< [m/s²]
  double max_correction_m = 1.0;       ///< registration moving the pose farther from the IMU prediction is rejected [m]
  double max_correction_deg = 5.0;     ///< ... or turning it more [deg]
  bool redeskew_first_keyframe = true; ///< deskew the first keyframe again once a velocity is known
  CovarianceConfig covariance;
};
template <class V>
void describe(V& v, OdometryConfig& c) {
  v.section("scan", c.scan, "scan clean-up before odometry");
  v.field("deskew", c.deskew, "motion-compensate every scan with the IMU (to the body frame at the scan stamp)");
  v.field("registration_voxel_m", c.registration_voxel_m,
          "scan points are voxel-filtered to this for registration [m]").range(0.0, 100.0);
  v.section("keyframes", c.keyframes, "keyframes ([P] d_o) and the registration map of the last K of them");
  v.section("registration", c.registration, "scan-to-keyframe-map registration (MARS surfels)");
  v.field("min_association_ratio", c.min_association_ratio,
          "a keyframe-map level is used only when at least this fraction of the registration points associate "
          "with its surfels (raises registration.min_associations per scan; sparse, partial fine levels bias "
          "the pose)").range(0.0, 10.0);
  v.section("init", c.init, "gravity-aligned odom frame from the first accelerometer samples");
  v.section("preintegration", c.preintegration, "IMU preintegration between scans");
  v.field("velocity_window_scans", c.velocity_window_scans,
          "velocity from the registered poses this many scans back and the IMU in between").range(1, 1000);
  v.field("estimate_gyro_bias", c.estimate_gyro_bias, "estimate the gyro bias from the registered rotations");
  v.field("gyro_bias_gain", c.gyro_bias_gain, "fraction of the measured gyro bias correction applied per scan")
      .range(0.0, 1.0);
  v.field("max_gyro_bias", c.max_gyro_bias, "the gyro bias estimate is clamped to this norm [rad/s]")
      .range(0.0, 10.0);
  v.field("gyro_bias_init", c.gyro_bias_init, "initial gyro bias [rad/s]").range(-10.0, 10.0);
  v.field("accel_bias_init", c.accel_bias_init, "accelerometer bias (not estimated) [m/s^2]").range(-100.0, 100.0);
  v.field("max_correction_m", c.max_correction_m,
          "a registration that moves the pose farther than this from the IMU prediction is rejected [m]")
      .range(0.0, 1e6);
  v.field("max_correction_deg", c.max_correction_deg, "... or turns it more than this [deg]").range(0.0, 360.0);
  v.field("redeskew_first_keyframe", c.redeskew_first_keyframe,
          "deskew the first keyframe again with the velocity known after the first velocity window");
  v.section("covariance", c.covariance, "covariance of the odometry constraint T_o ([P] d_o)");
}

class LidarOdometry {
 public:
  /// `imu` must outlive the odometry and hold the samples up to the end of
  /// every scan passed to process() (it may grow in between). `attitude` only
  /// for init.yaw = attitude.
  LidarOdometry(const OdometryConfig& config, const Eigen::Isometry3d& T_body_lidar,
                const std::vector<sensors::ImuSample>& imu, const sensors::ImuNoise& noise = {},
                const std::vector<sensors::AttitudeSample>* attitude = nullptr);

  /// Processes the next scan (lidar frame, per-point times since its stamp).
  /// Skipped (counted by the caller): a scan empty after clean-up, or one
  /// outside the IMU's time span. InputError: a stamp not after the previous
  /// scan's ("scan N", field 'stamp'); no IMU at all; IMU gaps (source "imu").
  ProcessedScan process(sensors::Scan scan);

  bool initialised() const { return initialised_; }
  const NavState& state() const { return state_; }
  const Eigen::Vector3d& gyro_bias() const { return bg_; }
  const KeyframeMap& keyframes() const { return keyframes_; }
  const OdometryConfig& config() const { return config_; }
  Eigen::Vector3d gravity() const { return Eigen::Vector3d(0.0, 0.0, -config_.init.gravity_mps2); }

 private:
  struct Registered {
    double stamp;
    Eigen::Isometry3d T;
  };
  void update_velocity_and_bias(double stamp, const Eigen::Isometry3d& T, const Eigen::Vector3d& v_pred);
  void redeskew_first_keyframe();

  OdometryConfig config_;
  Eigen::Isometry3d T_body_lidar_;
  const std::vector<sensors::ImuSample>& imu_;
  sensors::ImuNoise noise_;
  const std::vector<sensors::AttitudeSample>* attitude_;
  KeyframeMap keyframes_;
  bool initialised_ = false, has_prev_ = false;
  double prev_stamp_ = 0.0;
  NavState state_;
  Eigen::Vector3d bg_, ba_;
  std::deque<Registered> history_;
  // First keyframe, kept raw until it is deskewed again.
  std::optional<sensors::Scan> first_raw_;
  double first_sweep_end_ = 0.0;
};

}  // namespace georeg::odometry
