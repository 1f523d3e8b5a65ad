#pragma once
// Motion compensation ("deskew") of one LiDAR sweep ([P] III-B; MARS, KISS-ICP).
//
// A spinning LiDAR measures point i at its own time t_i = stamp + time_s[i]
// while the UAV moves. Deskewing re-expresses every point in ONE frame: the
// body (IMU) frame at the scan stamp t0 (the sweep's start, the instant of
// scans.csv and truth/scans.tum, and of every pose the odometry outputs):
//
//   p_b0 = T_b0_b(t_i) · T_body_lidar · p_lidar,i
//
// T_b0_b(t) is the body motion over the sweep. From the IMU (imu_scan_motion)
// it is the preintegrated motion of Basalt / Forster, with the velocity and
// gravity expressed in the body frame at t0:
//   R_b0_b(t) = ΔR(t),   p_b0_b(t) = v_b0 (t − t0) + ½ g_b0 (t − t0)² + Δp(t)
// (ΔR, Δp: preintegrated at the bias estimates; sensors/imu_preintegration.h).
// Without an IMU, a constant-velocity motion between two known poses works
// too (interpolated_motion).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

#include "georeg/sensors/imu_preintegration.h"
#include "georeg/sensors/measurements.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::odometry {

/// Body motion during one sweep, sampled: the body pose at t[k] in the body
/// frame at t0 = t.front(). Between samples rotation is slerped and position
/// interpolated linearly; outside [t.front(), t.back()] the end samples hold.
struct ScanMotion {
  std::vector<double> t;                  ///< ascending absolute times [s]; t.front() = t0
  std::vector<Eigen::Quaterniond> q_b0_b; ///< rotation of the body at t[k] in the body frame at t0
  std::vector<Eigen::Vector3d> p_b0_b;    ///< position of the body at t[k] in the body frame at t0 [m]

  double t0() const { return t.front(); }
  double t_end() const { return t.back(); }
  /// T_b0_b(time) (interpolated, clamped).
  Eigen::Isometry3d at(double time) const;
  /// No motion: every point is taken at t0.
  static ScanMotion identity(double t0);
};

/// Motion over [t0, t1] from the IMU, one sample per IMU sample boundary.
/// v_b0: velocity at t0 in the body frame at t0 [m/s]; g_b0: gravity in the
/// body frame at t0 [m/s²]; (bg, ba): bias estimates. Throws InputError
/// (source "imu") when the samples do not cover [t0, t1] or have a gap larger
/// than options.max_gap_s, or a sample is not finite.
ScanMotion imu_scan_motion(const std::vector<sensors::ImuSample>& imu, double t0, double t1,
                           const Eigen::Vector3d& v_b0, const Eigen::Vector3d& g_b0,
                           const Eigen::Vector3d& bg, const Eigen::Vector3d& ba,
                           const sensors::PreintegrationOptions& options = {});

/// Constant-velocity motion from the body pose at t0 to the one at t1 (both in
/// any common frame): T_b0_b(t) = interpolation of T_b0_b1 with (t − t0)/(t1 − t0),
/// extrapolated linearly up to t_end ≥ t1.
ScanMotion interpolated_motion(const Eigen::Isometry3d& T_w_b0, double t0,
                               const Eigen::Isometry3d& T_w_b1, double t1, double t_end);

struct DeskewStats {
  std::size_t points = 0;
  std::size_t time_outside = 0;   ///< points whose time lies outside the motion's span (clamped)
  bool has_time = false;          ///< the cloud had per-point times
};

/// Every point of `cloud_lidar` (lidar frame, per-point time_s since t0) in
/// the body frame at t0. All other fields are copied unchanged. A cloud
/// without per-point times is only transformed by T_body_lidar (no motion).
/// Non-finite points stay non-finite (drop them before or after).
sensors::PointCloud deskew(const sensors::PointCloud& cloud_lidar, const Eigen::Isometry3d& T_body_lidar,
                           const ScanMotion& motion, DeskewStats* stats = nullptr);

}  // namespace georeg::odometry
