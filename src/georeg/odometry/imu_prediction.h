#pragma once
// IMU prediction and velocity / gyro-bias estimates from registered poses
// (LiDAR-inertial odometry, [P] III-B; preintegration after Basalt, [P] III-E).
//
// With the preintegrated deltas (ΔR, Δv, Δp) over [t_i, t_j] (Δt) and gravity
// g in the odom frame:
//   R_j = R_i ΔR
//   v_j = v_i + g Δt + R_i Δv
//   p_j = p_i + v_i Δt + ½ g Δt² + R_i Δp
// Solving the last line for v_i gives the velocity from two registered poses
// (exact for constant biases), which the odometry uses instead of a noisy
// finite difference; the rotation residual Log(ΔR(bg)ᵀ R_iᵀ R_j) ≈ ∂ΔR/∂bg δbg
// gives a gyro bias correction.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <utility>

#include "georeg/sensors/imu_preintegration.h"

namespace georeg::odometry {

/// Body pose and velocity in the odom frame.
struct NavState {
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_odom = Eigen::Vector3d::Zero();  ///< [m/s]
};

/// State at t_j from the state at t_i and the preintegration over [t_i, t_j]
/// (deltas at the preintegration's own biases).
NavState predict(const NavState& s_i, const sensors::ImuPreintegration& pre, const Eigen::Vector3d& g_odom);

/// Velocities at t_i (first) and t_j (second) given the registered poses at
/// t_i and t_j (t_j − t_i = pre.dt() > 0).
std::pair<Eigen::Vector3d, Eigen::Vector3d> velocity_from_poses(const Eigen::Isometry3d& T_i,
                                                                const Eigen::Isometry3d& T_j,
                                                                const sensors::ImuPreintegration& pre,
                                                                const Eigen::Vector3d& g_odom);

/// Least-squares correction δbg of the preintegration's gyro bias that makes
/// its ΔR match R_iᵀ R_j (first order through ∂ΔR/∂bg).
Eigen::Vector3d gyro_bias_correction(const Eigen::Quaterniond& R_i, const Eigen::Quaterniond& R_j,
                                     const sensors::ImuPreintegration& pre);

}  // namespace georeg::odometry
