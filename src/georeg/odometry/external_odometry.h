#pragma once
// External odometry in place of the built-in one: a TUM file of body poses in
// some odom frame (e.g. from another LIO system), one per scan or denser.
//
// Per scan the pose at the stamp is interpolated (slerp / linear) between the
// bracketing TUM poses; scans outside the file's span, or inside a gap longer
// than max_gap_s, are skipped (counted). Deskew uses the same trajectory: the
// motion from the pose at the stamp to the pose at the end of the sweep
// (deskew.h interpolated_motion). Keyframes follow the same rule as the
// built-in odometry; T_o's covariance is a configured diagonal (the file has
// none). With IMU samples, the preintegration between scans is output too
// (zero bias estimates).
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "georeg/odometry/keyframe_map.h"
#include "georeg/odometry/scan_odometry.h"
#include "georeg/odometry/scan_preparation.h"
#include "georeg/sensors/imu_preintegration.h"
#include "georeg/sensors/measurements.h"

namespace georeg::odometry {

struct ExternalOdometryConfig {
  double max_gap_s = 0.5;              ///< no pose is interpolated across a larger gap between TUM poses [s]
  double sigma_translation_m = 0.02;   ///< σ of T_o per translation axis [m]
  double sigma_rotation_deg = 0.1;     ///< σ of T_o per rotation axis [deg]
};
template <class V>
void describe(V& v, ExternalOdometryConfig& c) {
  v.field("max_gap_s", c.max_gap_s, "no pose is interpolated across a larger gap between TUM poses [s]")
      .range(0.0, 1e6);
  v.field("sigma_translation_m", c.sigma_translation_m, "sigma of T_o per translation axis [m]").range(0.0, 1e6);
  v.field("sigma_rotation_deg", c.sigma_rotation_deg, "sigma of T_o per rotation axis [deg]").range(0.0, 360.0);
}

/// The pose at t interpolated in a trajectory (strictly increasing t), or
/// nullopt outside its span or inside a gap > max_gap_s.
std::optional<Eigen::Isometry3d> interpolate_pose(const sensors::Trajectory& traj, double t, double max_gap_s);

class ExternalOdometry {
 public:
  /// `poses`: body in odom (read_tum). `imu` may be empty (no preintegration).
  ExternalOdometry(sensors::Trajectory poses, std::string source, ExternalOdometryConfig config,
                   KeyframeConfig keyframes, ScanPreparationConfig scan, bool deskew,
                   const Eigen::Isometry3d& T_body_lidar, const std::vector<sensors::ImuSample>& imu,
                   const sensors::ImuNoise& noise = {}, sensors::PreintegrationOptions preintegration = {});

  /// As LidarOdometry::process (same skips and errors, except that no IMU is needed).
  ProcessedScan process(sensors::Scan scan);

 private:
  sensors::Trajectory poses_;
  std::string source_;
  ExternalOdometryConfig config_;
  KeyframeConfig keyframes_;
  ScanPreparationConfig scan_;
  bool deskew_;
  Eigen::Isometry3d T_body_lidar_;
  const std::vector<sensors::ImuSample>& imu_;
  sensors::ImuNoise noise_;
  sensors::PreintegrationOptions preintegration_;
  bool has_prev_ = false, has_kf_ = false;
  double prev_stamp_ = 0.0;
  Eigen::Isometry3d T_prev_ = Eigen::Isometry3d::Identity();
  std::size_t kf_id_ = 0, kf_count_ = 0, kf_scan_ = 0;
  double kf_stamp_ = 0.0;
  Eigen::Isometry3d T_kf_ = Eigen::Isometry3d::Identity();
};

}  // namespace georeg::odometry
