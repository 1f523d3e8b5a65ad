#pragma once
// IMU preintegration between two scan stamps ([P] III-E: "Preintegrated IMU
// measurements connect consecutive scans", following Basalt / Forster et al.).
//
// Deltas are expressed in the body frame at the start time t_i:
//   dR = R_i^T R_j,  dv = R_i^T (v_j - v_i - g dt),  dp = R_i^T (p_j - p_i - v_i dt - g dt^2/2)
// with g the gravity vector in the world/odom frame (e.g. [0, 0, -9.80665]).
// They are integrated at the bias linearisation point (bg0, ba0) and corrected
// to first order for other biases through the bias Jacobians (Basalt style).
// Rotation errors are right perturbations, as everywhere in georeg
// (geometry/so3.h). Error-state and residual ordering: [p, R, v] (9-D).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "georeg/geometry/so3.h"
#include "georeg/sensors/measurements.h"

namespace georeg::sensors {

/// Continuous-time IMU noise (datasheet units).
struct ImuNoise {
  double gyro_noise_density = 0.005;       ///< [rad/s/sqrt(Hz)] white gyro noise
  double accel_noise_density = 0.05;       ///< [m/s^2/sqrt(Hz)] white accel noise
  double gyro_bias_random_walk = 4e-5;     ///< [rad/s^2/sqrt(Hz)]
  double accel_bias_random_walk = 1e-3;    ///< [m/s^3/sqrt(Hz)]
};
template <class V>
void describe(V& v, ImuNoise& c) {
  v.field("gyro_noise_density", c.gyro_noise_density, "gyro white noise density [rad/s/sqrt(Hz)]");
  v.field("accel_noise_density", c.accel_noise_density, "accelerometer white noise density [m/s^2/sqrt(Hz)]");
  v.field("gyro_bias_random_walk", c.gyro_bias_random_walk, "gyro bias random walk [rad/s^2/sqrt(Hz)]");
  v.field("accel_bias_random_walk", c.accel_bias_random_walk, "accelerometer bias random walk [m/s^3/sqrt(Hz)]");
}

class ImuPreintegration {
 public:
  using Vec3 = Eigen::Vector3d;
  using Mat3 = Eigen::Matrix3d;
  using Mat9 = Eigen::Matrix<double, 9, 9>;

  ImuPreintegration(const Vec3& bg0, const Vec3& ba0, const ImuNoise& noise);

  /// Integrates one sample held constant over dt [s] (dt > 0).
  void integrate(double dt, const Vec3& gyro, const Vec3& accel);

  double dt() const { return dt_; }
  const Vec3& bg0() const { return bg0_; }
  const Vec3& ba0() const { return ba0_; }
  /// Deltas at the linearisation biases.
  const Eigen::Quaterniond& dR() const { return dR_; }
  const Vec3& dv() const { return dv_; }
  const Vec3& dp() const { return dp_; }
  /// Covariance of [dp, dR, dv] (9x9) from the white measurement noise.
  const Mat9& covariance() const { return cov_; }
  /// Bias Jacobians d(delta)/d(bias), right-perturbation for dR.
  const Mat3& dR_dbg() const { return dR_dbg_; }
  const Mat3& dv_dbg() const { return dv_dbg_; }
  const Mat3& dv_dba() const { return dv_dba_; }
  const Mat3& dp_dbg() const { return dp_dbg_; }
  const Mat3& dp_dba() const { return dp_dba_; }

  /// 9-D residual [r_p, r_R, r_v] of the states at t_i and t_j with biases
  /// (bg, ba) held over the interval; templated for Ceres Jets.
  template <class T>
  Eigen::Matrix<T, 9, 1> residual(const Eigen::Quaternion<T>& R_i, const geometry::Vec3<T>& p_i,
                                  const geometry::Vec3<T>& v_i, const Eigen::Quaternion<T>& R_j,
                                  const geometry::Vec3<T>& p_j, const geometry::Vec3<T>& v_j,
                                  const geometry::Vec3<T>& bg, const geometry::Vec3<T>& ba,
                                  const Vec3& gravity) const {
    using V3 = geometry::Vec3<T>;
    const V3 dbg = bg - bg0_.cast<T>();
    const V3 dba = ba - ba0_.cast<T>();
    const Eigen::Quaternion<T> dR_corr =
        dR_.cast<T>() * geometry::so3::exp<T>(V3(dR_dbg_.cast<T>() * dbg));
    const V3 dv_corr = dv_.cast<T>() + dv_dbg_.cast<T>() * dbg + dv_dba_.cast<T>() * dba;
    const V3 dp_corr = dp_.cast<T>() + dp_dbg_.cast<T>() * dbg + dp_dba_.cast<T>() * dba;
    const T dt(dt_);
    const V3 g = gravity.cast<T>();
    const Eigen::Quaternion<T> Ri_inv = R_i.conjugate();
    Eigen::Matrix<T, 9, 1> r;
    r.template segment<3>(0) = Ri_inv * V3(p_j - p_i - v_i * dt - T(0.5) * g * dt * dt) - dp_corr;
    r.template segment<3>(3) = geometry::so3::log<T>(Eigen::Quaternion<T>(dR_corr.conjugate() * Ri_inv * R_j));
    r.template segment<3>(6) = Ri_inv * V3(v_j - v_i - g * dt) - dv_corr;
    return r;
  }

 private:
  Vec3 bg0_, ba0_;
  ImuNoise noise_;
  double dt_ = 0.0;
  Eigen::Quaterniond dR_ = Eigen::Quaterniond::Identity();
  Vec3 dv_ = Vec3::Zero(), dp_ = Vec3::Zero();
  Mat9 cov_ = Mat9::Zero();
  Mat3 dR_dbg_ = Mat3::Zero(), dv_dbg_ = Mat3::Zero(), dv_dba_ = Mat3::Zero();
  Mat3 dp_dbg_ = Mat3::Zero(), dp_dba_ = Mat3::Zero();
};

/// Options for preintegrating a window of samples.
struct PreintegrationOptions {
  double max_gap_s = 0.05;  ///< a gap between IMU samples larger than this is an error [s]
};
template <class V>
void describe(V& v, PreintegrationOptions& c) {
  v.field("max_gap_s", c.max_gap_s, "largest allowed gap between IMU samples inside a window [s]");
}

/// Preintegrates the samples covering [t0, t1] (samples sorted by time; the
/// first and last intervals are clipped to the window; each sample is held
/// until the next one). Throws InputError (source "imu") when the window is
/// not covered, is empty (t1 <= t0) or has a gap larger than max_gap_s.
ImuPreintegration preintegrate(const std::vector<ImuSample>& imu, double t0, double t1,
                               const Eigen::Vector3d& bg, const Eigen::Vector3d& ba,
                               const ImuNoise& noise, const PreintegrationOptions& options = {});

}  // namespace georeg::sensors
