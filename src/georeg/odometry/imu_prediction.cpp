#include "georeg/odometry/imu_prediction.h"

#include "georeg/geometry/so3.h"

namespace georeg::odometry {

NavState predict(const NavState& s, const sensors::ImuPreintegration& pre, const Eigen::Vector3d& g) {
  const double dt = pre.dt();
  const Eigen::Matrix3d R_i = s.T_odom_body.linear();
  const Eigen::Vector3d p_i = s.T_odom_body.translation();
  NavState out;
  out.T_odom_body.linear() = (Eigen::Quaterniond(R_i) * pre.dR()).normalized().toRotationMatrix();
  out.T_odom_body.translation() = p_i + s.v_odom * dt + 0.5 * g * dt * dt + R_i * pre.dp();
  out.v_odom = s.v_odom + g * dt + R_i * pre.dv();
  return out;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> velocity_from_poses(const Eigen::Isometry3d& T_i,
                                                                const Eigen::Isometry3d& T_j,
                                                                const sensors::ImuPreintegration& pre,
                                                                const Eigen::Vector3d& g) {
  const double dt = pre.dt();
  const Eigen::Matrix3d R_i = T_i.linear();
  const Eigen::Vector3d v_i =
      (T_j.translation() - T_i.translation() - 0.5 * g * dt * dt - R_i * pre.dp()) / dt;
  return {v_i, v_i + g * dt + R_i * pre.dv()};
}

Eigen::Vector3d gyro_bias_correction(const Eigen::Quaterniond& R_i, const Eigen::Quaterniond& R_j,
                                     const sensors::ImuPreintegration& pre) {
  const Eigen::Quaterniond err = pre.dR().conjugate() * R_i.conjugate() * R_j;
  const Eigen::Vector3d r = geometry::so3::log<double>(err.normalized());
  // ΔR(bg0 + δ) ≈ ΔR Exp(J δ): choose δ with J δ = r.
  return pre.dR_dbg().colPivHouseholderQr().solve(r);
}

}  // namespace georeg::odometry
