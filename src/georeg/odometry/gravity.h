#pragma once
// The gravity-aligned odometry frame ([P] III-B; DESIGN.md §2 "odom").
//
// odom: z up along −gravity, origin at the body position of the first
// processed scan. Roll and pitch come from the mean specific force of the
// first accelerometer samples (at rest or in steady flight the accelerometer
// measures −g in the body frame: f ≈ R_odom_bodyᵀ (0, 0, +|g|)). Yaw is a
// choice: 0 (default; the body's heading at the first scan is the odom x
// axis) or the AHRS yaw of attitude.csv at that instant (odom x then points
// roughly east, ENU convention).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <utility>
#include <vector>

#include "georeg/sensors/measurements.h"

namespace georeg::odometry {

enum class InitialYaw { kZero, kAttitude };
constexpr auto enum_entries(InitialYaw) {
  return std::array{std::pair{InitialYaw::kZero, "zero"}, std::pair{InitialYaw::kAttitude, "attitude"}};
}

struct GravityInitConfig {
  double window_s = 0.5;                ///< accelerometer averaging window after the first scan stamp [s]
  double gravity_mps2 = 9.80665;        ///< |g| [m/s²]
  double max_norm_deviation = 1.5;      ///< | |mean f| − |g| | above this: UAV accelerating, refuse [m/s²]
  InitialYaw yaw = InitialYaw::kZero;   ///< yaw of the odom frame
};
template <class V>
void describe(V& v, GravityInitConfig& c) {
  v.field("window_s", c.window_s, "roll/pitch from the mean accelerometer over this window after the first scan [s]")
      .range(1e-3, 60.0);
  v.field("gravity_mps2", c.gravity_mps2, "magnitude of gravity [m/s^2] (standard 9.80665)").range(9.7, 9.9);
  v.field("max_norm_deviation", c.max_norm_deviation,
          "refuse to initialise when |mean accel| differs from g by more than this [m/s^2] (UAV accelerating)")
      .range(0.0, 100.0);
  v.field("yaw", c.yaw, "odom frame yaw: zero (body heading at the first scan) or attitude (AHRS yaw, ENU)");
}

/// R_odom_body at t0 from the accelerometer samples in [t0, t0 + window_s]
/// (yaw 0; at least one sample needed). `attitude` (body → ENU) gives the yaw
/// when config.yaw is kAttitude (interpolated at t0; clamped to its span).
/// Throws InputError (source "imu") when no sample lies in the window or the
/// mean specific force is not close to |g|, (source "attitude") when the
/// attitude yaw is asked for but there are no attitude samples.
Eigen::Quaterniond initial_attitude(const std::vector<sensors::ImuSample>& imu, double t0,
                                    const GravityInitConfig& config,
                                    const std::vector<sensors::AttitudeSample>* attitude = nullptr);

/// The rotation with the same roll and pitch as q and yaw 0 (heading of the
/// body x axis projected on the horizontal plane along odom x).
Eigen::Quaterniond remove_yaw(const Eigen::Quaterniond& q);

/// Yaw [rad] of q's body x axis about z (atan2 of its horizontal projection).
double heading(const Eigen::Quaterniond& q);

}  // namespace georeg::odometry
