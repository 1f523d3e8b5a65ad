#include "georeg/sensors/imu_preintegration.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "georeg/common/error.h"

namespace georeg::sensors {

namespace so3 = geometry::so3;

ImuPreintegration::ImuPreintegration(const Vec3& bg0, const Vec3& ba0, const ImuNoise& noise)
    : bg0_(bg0), ba0_(ba0), noise_(noise) {}

void ImuPreintegration::integrate(double dt, const Vec3& gyro, const Vec3& accel) {
  const Vec3 a = accel - ba0_;
  const Vec3 w = gyro - bg0_;
  const Vec3 phi = w * dt;
  const Eigen::Quaterniond dRk = so3::exp<double>(phi);
  const Mat3 dRk_T = dRk.toRotationMatrix().transpose();
  const Mat3 Jr = so3::right_jacobian<double>(phi);
  // Midpoint rule: the specific force is rotated with the attitude at the
  // middle of the step, R_half = dR Exp(phi/2), which makes the deltas second
  // order accurate in dt (the plain Euler rule is off by |w| dt |a| / 2 per s).
  const Mat3 half = so3::exp<double>(Vec3(0.5 * phi)).toRotationMatrix();
  const Mat3 R = dR_.toRotationMatrix();
  const Mat3 R_half = R * half;
  // d(R Exp(dphi) half a)/d(dphi) = -R_half hat(a) half^T.
  const Mat3 H = R_half * so3::hat<double>(a) * half.transpose();

  // Error-state transition, ordering [p, R, v] (right perturbation on dR).
  Mat9 A = Mat9::Identity();
  A.block<3, 3>(0, 3) = -0.5 * H * dt * dt;
  A.block<3, 3>(0, 6) = Mat3::Identity() * dt;
  A.block<3, 3>(3, 3) = dRk_T;
  A.block<3, 3>(6, 3) = -H * dt;
  Eigen::Matrix<double, 9, 6> B = Eigen::Matrix<double, 9, 6>::Zero();  // [gyro, accel] noise
  B.block<3, 3>(0, 3) = 0.5 * R_half * dt * dt;
  B.block<3, 3>(3, 0) = Jr * dt;
  B.block<3, 3>(6, 3) = R_half * dt;
  // Discrete white-noise variances from the densities: sigma_d^2 = density^2 / dt.
  Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
  Q.diagonal().head<3>().setConstant(noise_.gyro_noise_density * noise_.gyro_noise_density / dt);
  Q.diagonal().tail<3>().setConstant(noise_.accel_noise_density * noise_.accel_noise_density / dt);
  cov_ = A * cov_ * A.transpose() + B * Q * B.transpose();

  // Bias Jacobians (use the values before this step's update).
  dp_dbg_ += dv_dbg_ * dt - 0.5 * H * dR_dbg_ * dt * dt;
  dp_dba_ += dv_dba_ * dt - 0.5 * R_half * dt * dt;
  dv_dbg_ += -H * dR_dbg_ * dt;
  dv_dba_ += -R_half * dt;
  dR_dbg_ = dRk_T * dR_dbg_ - Jr * dt;

  // Deltas.
  const Vec3 f = R_half * a;
  dp_ += dv_ * dt + 0.5 * f * dt * dt;
  dv_ += f * dt;
  dR_ = (dR_ * dRk).normalized();
  dt_ += dt;
}

ImuPreintegration preintegrate(const std::vector<ImuSample>& imu, double t0, double t1,
                               const Eigen::Vector3d& bg, const Eigen::Vector3d& ba,
                               const ImuNoise& noise, const PreintegrationOptions& options) {
  auto window = [&] { return "window [" + std::to_string(t0) + ", " + std::to_string(t1) + "] s"; };
  if (!(t1 > t0)) throw InputError("imu", "", "empty preintegration " + window());
  if (imu.empty()) throw InputError("imu", "", "no IMU samples for " + window());
  if (imu.front().t > t0 || imu.back().t < t1) {
    throw InputError("imu", "", window() + " not covered by the IMU samples [" +
                                    std::to_string(imu.front().t) + ", " +
                                    std::to_string(imu.back().t) + "] s");
  }
  // Last sample at or before t0.
  auto it = std::upper_bound(imu.begin(), imu.end(), t0,
                             [](double t, const ImuSample& s) { return t < s.t; });
  std::size_t k = static_cast<std::size_t>(std::distance(imu.begin(), it)) - 1;
  ImuPreintegration pre(bg, ba, noise);
  double t = t0;
  while (t < t1) {
    const double t_next = (k + 1 < imu.size()) ? std::min(imu[k + 1].t, t1) : t1;
    if (k + 1 < imu.size() && imu[k + 1].t - imu[k].t > options.max_gap_s) {
      throw InputError("imu", "t=" + std::to_string(imu[k].t) + " s",
                       "gap of " + std::to_string(imu[k + 1].t - imu[k].t) +
                           " s between IMU samples exceeds max_gap_s = " +
                           std::to_string(options.max_gap_s) + " s");
    }
    if (!imu[k].gyro.allFinite() || !imu[k].accel.allFinite()) {
      throw InputError("imu", "t=" + std::to_string(imu[k].t) + " s", "non-finite IMU sample");
    }
    const double dt = t_next - t;
    if (dt > 0.0) pre.integrate(dt, imu[k].gyro, imu[k].accel);
    t = t_next;
    ++k;
  }
  return pre;
}

}  // namespace georeg::sensors
