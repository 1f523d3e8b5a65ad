#pragma once
// A synthetic flight for the graph tests and benchmarks: a smooth true
// trajectory (itself a cubic B-spline, so the graph's spline can represent it
// exactly), odometry with drift, IMU from the true derivatives with noise and
// a constant bias, raw GNSS with noise (and optional gross outliers), refined
// poses and relative constraints. Deterministic for a seed.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "georeg/geometry/b_spline.h"
#include "georeg/geometry/se3.h"
#include "georeg/graph/inputs.h"
#include "georeg/sensors/imu_preintegration.h"
#include "georeg/sensors/measurements.h"

namespace georeg::graph::testing {

struct FlightOptions {
  double duration_s = 20.0;
  double scan_rate_hz = 10.0;
  double imu_rate_hz = 200.0;
  double gnss_rate_hz = 1.0;
  double refined_period_s = 5.0;  ///< 0: no refined poses
  int keyframe_every = 5;         ///< scans per keyframe
  double odom_sigma_m = 0.01;     ///< per-scan odometry noise (translation) [m]
  double odom_sigma_rad = 0.001;  ///< ... rotation [rad]
  double gnss_sigma_m = 0.5;       ///< white noise per axis [m]
  double gnss_reported_sigma_m = 0.0;  ///< sigma in the fixes' covariance (0: gnss_sigma_m)
  double gnss_bias_sigma_m = 0.0;  ///< stationary sigma of a Gauss-Markov bias per axis [m] (multipath)
  double gnss_bias_tau_s = 30.0;   ///< its correlation time [s]
  double refined_sigma_m = 0.03;
  double refined_sigma_rad = 0.002;
  double outlier_share = 0.0;     ///< fraction of GNSS fixes displaced by outlier_m
  double outlier_m = 300.0;       ///< offset of outliers, all in one direction (a locked-on reflection)
  double odom_yaw_deg = 30.0;     ///< yaw of the odom frame in the map (attitude source error)
  Eigen::Vector3d odom_offset = Eigen::Vector3d(120.0, -40.0, 3.0);  ///< odom origin in the map [m]
  bool imu = true;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d(0.002, -0.001, 0.0015);
  Eigen::Vector3d accel_bias = Eigen::Vector3d(0.03, -0.02, 0.04);
  double gyro_noise = 0.002;   ///< per-sample sigma [rad/s]
  double accel_noise = 0.02;   ///< per-sample sigma [m/s^2]
  double relative_period_s = 0.0;  ///< > 0: relative constraints between times this far apart
  unsigned seed = 7;
};

struct Flight {
  geometry::CubicBSpline truth;   ///< body -> map
  geometry::SE3d T_map_odom;      ///< the true anchor
  GraphInput input;
  std::vector<double> stamps;
  std::vector<bool> gnss_outlier;
};

inline double gravity() { return 9.80665; }

/// True pose at time t (smooth, a few metres per second, gentle turns).
inline geometry::SE3d true_pose(double t) {
  const double w = 0.12;
  const Eigen::Vector3d p(40.0 * std::sin(w * t) + 2.0 * t, 25.0 * std::sin(2.0 * w * t), 30.0 + 3.0 * std::sin(0.3 * t));
  const double yaw = 0.5 * std::sin(0.1 * t) + 0.03 * t;
  const double roll = 0.05 * std::sin(0.7 * t), pitch = 0.04 * std::cos(0.5 * t);
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return geometry::SE3d(q, p);
}

inline Flight make_flight(const FlightOptions& o, double knot_dt = 0.1) {
  Flight f;
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto nvec = [&](double s) { return Eigen::Vector3d(s * n01(rng), s * n01(rng), s * n01(rng)); };

  // Truth: a spline whose knots sample true_pose, on the same knot grid the
  // graph will use (t0 = first scan stamp, dt = knot_dt).
  const double t0 = 100.0;
  const std::size_t n_knots = static_cast<std::size_t>(std::ceil(o.duration_s / knot_dt)) + 4;
  std::vector<geometry::SE3d> knots;
  for (std::size_t k = 0; k < n_knots; ++k) knots.push_back(true_pose((static_cast<double>(k) - 1.0) * knot_dt));
  f.truth = geometry::CubicBSpline(t0, knot_dt, knots);
  const double t_end = t0 + o.duration_s;

  f.T_map_odom = geometry::SE3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(o.odom_yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ())), o.odom_offset);
  const geometry::SE3d T_odom_map = f.T_map_odom.inverse();
  auto truth_odom = [&](double t) { return T_odom_map * f.truth.pose(t); };

  // Scans and odometry (d_o to the previous keyframe, with noise; the
  // odometry poses are the chain of the measurements, so they drift).
  const std::size_t n_scans = static_cast<std::size_t>(std::floor(o.duration_s * o.scan_rate_hz)) + 1;
  for (std::size_t s = 0; s < n_scans; ++s) f.stamps.push_back(t0 + static_cast<double>(s) / o.scan_rate_hz);
  Matrix6d cov_o = Matrix6d::Zero();
  cov_o.diagonal() << Eigen::Vector3d::Constant(o.odom_sigma_m * o.odom_sigma_m),
      Eigen::Vector3d::Constant(o.odom_sigma_rad * o.odom_sigma_rad);
  std::vector<geometry::SE3d> est(n_scans);
  est[0] = truth_odom(f.stamps[0]);
  std::size_t kf = 0;
  for (std::size_t s = 1; s < n_scans; ++s) {
    const geometry::SE3d T_true = truth_odom(f.stamps[kf]).inverse() * truth_odom(f.stamps[s]);
    geometry::Vec6<double> xi;
    xi << nvec(o.odom_sigma_m), nvec(o.odom_sigma_rad);
    const geometry::SE3d T_o = T_true * geometry::se3::exp(xi);
    f.input.odometry.push_back({f.stamps[kf], f.stamps[s], T_o, cov_o});
    est[s] = est[kf] * T_o;
    if (s % static_cast<std::size_t>(o.keyframe_every) == 0) kf = s;
  }
  for (std::size_t s = 0; s < n_scans; ++s) f.input.scans.push_back({f.stamps[s], est[s]});

  // IMU from the truth's derivatives (odom frame is gravity aligned).
  if (o.imu) {
    std::vector<sensors::ImuSample> imu;
    const double dt_imu = 1.0 / o.imu_rate_hz;
    const Eigen::Vector3d g(0, 0, -gravity());
    const std::size_t n_imu = static_cast<std::size_t>(std::ceil(o.duration_s * o.imu_rate_hz)) + 2;
    for (std::size_t i = 0; i < n_imu; ++i) {
      const double t = t0 + static_cast<double>(i) * dt_imu;
      const double tc = std::min(t, f.truth.t_max());
      const geometry::SE3d T = truth_odom(tc);
      const Eigen::Vector3d a_odom = T_odom_map.q * f.truth.linear_acceleration_world(tc);
      sensors::ImuSample m;
      m.t = t;
      m.gyro = f.truth.angular_velocity_body(tc) + o.gyro_bias + nvec(o.gyro_noise);
      m.accel = T.q.conjugate() * (a_odom - g) + o.accel_bias + nvec(o.accel_noise);
      imu.push_back(m);
    }
    sensors::ImuNoise noise;
    noise.gyro_noise_density = o.gyro_noise / std::sqrt(o.imu_rate_hz);
    noise.accel_noise_density = o.accel_noise / std::sqrt(o.imu_rate_hz);
    for (std::size_t s = 1; s < n_scans; ++s) {
      ImuInput in;
      in.t_from = f.stamps[s - 1];
      in.t_to = f.stamps[s];
      in.preintegration = sensors::preintegrate(imu, in.t_from, in.t_to, Eigen::Vector3d::Zero(),
                                                Eigen::Vector3d::Zero(), noise);
      f.input.imu.push_back(std::move(in));
    }
  }

  // Raw GNSS (map frame).
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double reported = o.gnss_reported_sigma_m > 0.0 ? o.gnss_reported_sigma_m : o.gnss_sigma_m;
  const double phi = std::exp(-1.0 / (o.gnss_rate_hz * o.gnss_bias_tau_s));
  // The bias draws only when configured, so flights without it keep their random stream.
  const bool gnss_bias = o.gnss_bias_sigma_m > 0.0;
  Eigen::Vector3d bias = gnss_bias ? nvec(o.gnss_bias_sigma_m) : Eigen::Vector3d::Zero();
  for (double t = t0; t <= f.truth.t_max() && t <= t_end; t += 1.0 / o.gnss_rate_hz) {
    AbsolutePositionInput g;
    g.t = t;
    g.p_map = f.truth.position(t) + bias + nvec(o.gnss_sigma_m);
    if (gnss_bias) bias = phi * bias + nvec(o.gnss_bias_sigma_m * std::sqrt(1.0 - phi * phi));
    g.covariance = Eigen::Matrix3d::Identity() * reported * reported;
    const bool outlier = u01(rng) < o.outlier_share;
    if (outlier) {
      g.p_map += Eigen::Vector3d(0.8, 0.6, 0.05) * o.outlier_m + nvec(0.1 * o.outlier_m);
    }
    f.gnss_outlier.push_back(outlier);
    f.input.gnss.push_back(g);
  }

  // Refined poses (map frame) with their information.
  if (o.refined_period_s > 0.0) {
    Matrix6d cov = Matrix6d::Zero();
    cov.diagonal() << Eigen::Vector3d::Constant(o.refined_sigma_m * o.refined_sigma_m),
        Eigen::Vector3d::Constant(o.refined_sigma_rad * o.refined_sigma_rad);
    std::size_t id = 0;
    for (double t = t0 + 0.5 * o.refined_period_s; t < t_end; t += o.refined_period_s) {
      AbsolutePoseInput a;
      a.t = t;
      geometry::Vec6<double> xi;
      xi << nvec(o.refined_sigma_m), nvec(o.refined_sigma_rad);
      a.T_map_body = f.truth.pose(t) * geometry::se3::exp(xi);
      a.information = cov.inverse();
      a.local_map = id++;
      f.input.refined.push_back(a);
    }
  }

  // Relative constraints between times relative_period_s apart (local maps).
  if (o.relative_period_s > 0.0) {
    for (double t = t0 + 1.0; t + o.relative_period_s < t_end; t += o.relative_period_s) {
      RelativeInput r;
      r.t_from = t;
      r.t_to = t + o.relative_period_s;
      geometry::Vec6<double> xi;
      xi << nvec(o.refined_sigma_m), nvec(o.refined_sigma_rad);
      r.T_rel = truth_odom(r.t_from).inverse() * truth_odom(r.t_to) * geometry::se3::exp(xi);
      r.covariance = Matrix6d::Zero();
      r.covariance.diagonal() << Eigen::Vector3d::Constant(o.refined_sigma_m * o.refined_sigma_m),
          Eigen::Vector3d::Constant(o.refined_sigma_rad * o.refined_sigma_rad);
      f.input.relative.push_back(r);
    }
  }
  return f;
}

/// RMS position error of a result trajectory against the truth [m].
inline double position_rmse(const geometry::CubicBSpline& truth, const sensors::Trajectory& traj) {
  double s = 0.0;
  for (const auto& p : traj) s += (p.p - truth.position(p.t)).squaredNorm();
  return traj.empty() ? 0.0 : std::sqrt(s / static_cast<double>(traj.size()));
}

}  // namespace georeg::graph::testing
