#pragma once
// Test helpers: an analytic world (ground plane + axis-aligned boxes), an
// analytic body trajectory with exact IMU samples, and a spinning LiDAR that
// fires every column at its own time and pose (like the simulator).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "georeg/sensors/measurements.h"

namespace georeg::odometry::test {

struct Box {
  Eigen::Vector3d lo, hi;
};

struct World {
  double ground_z = 0.0;
  std::vector<Box> boxes;

  /// Distance along the unit ray o + s d to the first surface, or +inf.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range, std::uint8_t* label) const {
    double best = std::numeric_limits<double>::infinity();
    if (d.z() < -1e-12) {
      const double s = (ground_z - o.z()) / d.z();
      if (s > 0.0) {
        best = s;
        *label = 1;
      }
    }
    for (const Box& b : boxes) {
      double t0 = 0.0, t1 = max_range;
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (std::abs(d[a]) < 1e-12) {
          if (o[a] < b.lo[a] || o[a] > b.hi[a]) hit = false;
          continue;
        }
        double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) hit = false;
      }
      if (hit && t0 > 0.0 && t0 < best) {
        best = t0;
        *label = 2;
      }
    }
    return best <= max_range ? best : std::numeric_limits<double>::infinity();
  }

  /// Distance of p to the nearest surface (for checking deskewed points).
  double distance(const Eigen::Vector3d& p) const {
    double d = std::abs(p.z() - ground_z);
    for (const Box& b : boxes) {
      // Distance to the box surface.
      const Eigen::Vector3d q = p.cwiseMax(b.lo).cwiseMin(b.hi);
      const bool inside = (q - p).norm() == 0.0;
      double e;
      if (inside) {
        e = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) e = std::min({e, p[a] - b.lo[a], b.hi[a] - p[a]});
      } else {
        e = (q - p).norm();
      }
      d = std::min(d, e);
    }
    return d;
  }
};

/// A street scene: ground plus blocks of varying height on both sides of x.
inline World street_world() {
  World w;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> h(6.0, 18.0), wd(6.0, 12.0), gap(2.0, 6.0);
  for (int side : {-1, 1}) {
    double x = -40.0;
    while (x < 80.0) {
      const double width = wd(rng), depth = wd(rng), height = h(rng);
      const double y0 = side > 0 ? 8.0 + gap(rng) * 0.3 : -8.0 - depth - gap(rng) * 0.3;
      w.boxes.push_back({Eigen::Vector3d(x, y0, 0.0), Eigen::Vector3d(x + width, y0 + depth, height)});
      x += width + gap(rng);
    }
  }
  // Street furniture (kiosks, parked vans, pillars) every few metres: without
  // it the street is a corridor that does not constrain x.
  std::uniform_real_distribution<double> step(3.0, 7.0), lat(-5.0, 4.0), size(0.6, 2.0), top(1.0, 3.5);
  for (double x = -35.0; x < 80.0; x += step(rng)) {
    const double y = lat(rng), sx = size(rng), sy = size(rng);
    w.boxes.push_back({Eigen::Vector3d(x, y, 0.0), Eigen::Vector3d(x + sx, y + sy, top(rng))});
  }
  return w;
}

/// Body trajectory on a warped time S(t) (S = t by default; with hold_s /
/// ramp_s the body rests until hold_s, then speeds up smoothly over ramp_s):
/// p(t) = p0 + v0 S + ½ a0 S² + amp sin(w S) (per axis),
/// R(t) = Rz(yaw0 + yaw_rate S) R_tilt.
struct Motion {
  Eigen::Vector3d p0{0.0, 0.0, 8.0};
  Eigen::Vector3d v0{2.0, 0.0, 0.0};
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d amp{0.0, 0.6, 0.3};
  double w = 1.3;  ///< [rad/s] of the sinusoids
  double yaw0 = 0.0, yaw_rate = 0.0;
  Eigen::Quaterniond tilt = Eigen::Quaterniond::Identity();
  double gravity = 9.80665;
  double hold_s = -1e9, ramp_s = 0.0;

  // S(t), S'(t), S''(t): rest, then (1 - cos) speed-up, then S' = 1.
  void warp(double t, double& S, double& dS, double& ddS) const {
    const double u = t - hold_s;
    if (u <= 0.0) {
      S = dS = ddS = 0.0;
    } else if (u < ramp_s) {
      const double k = M_PI / ramp_s;
      S = 0.5 * u - std::sin(k * u) / (2.0 * k);
      dS = 0.5 * (1.0 - std::cos(k * u));
      ddS = 0.5 * k * std::sin(k * u);
    } else {
      S = 0.5 * ramp_s + (u - ramp_s);
      dS = 1.0;
      ddS = 0.0;
    }
  }
  double S(double t) const {
    double s, d, dd;
    warp(t, s, d, dd);
    return hold_s < -1e8 ? t : s;
  }
  Eigen::Quaterniond q(double t) const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(yaw0 + yaw_rate * S(t), Eigen::Vector3d::UnitZ())) * tilt;
  }
  Eigen::Vector3d p(double t) const {
    const double s = S(t);
    return p0 + v0 * s + 0.5 * a0 * s * s + amp * std::sin(w * s);
  }
  Eigen::Vector3d v(double t) const {
    double s = t, d = 1.0, dd = 0.0;
    if (hold_s > -1e8) warp(t, s, d, dd);
    return (v0 + a0 * s + amp * w * std::cos(w * s)) * d;
  }
  Eigen::Vector3d a(double t) const {
    double s = t, d = 1.0, dd = 0.0;
    if (hold_s > -1e8) warp(t, s, d, dd);
    return (a0 - amp * w * w * std::sin(w * s)) * d * d + (v0 + a0 * s + amp * w * std::cos(w * s)) * dd;
  }
  double yaw_rate_at(double t) const {
    double s = t, d = 1.0, dd = 0.0;
    if (hold_s > -1e8) warp(t, s, d, dd);
    return yaw_rate * d;
  }
  Eigen::Isometry3d pose(double t) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q(t).toRotationMatrix();
    T.translation() = p(t);
    return T;
  }
  sensors::ImuSample imu(double t) const {
    sensors::ImuSample s;
    s.t = t;
    s.gyro = tilt.conjugate() * Eigen::Vector3d(0.0, 0.0, yaw_rate_at(t));
    s.accel = q(t).conjugate() * (a(t) - Eigen::Vector3d(0.0, 0.0, -gravity));
    return s;
  }
  std::vector<sensors::ImuSample> imu_samples(double t0, double t1, double rate) const {
    std::vector<sensors::ImuSample> out;
    const auto n = static_cast<int>(std::floor((t1 - t0) * rate + 1e-9));
    for (int k = 0; k <= n; ++k) out.push_back(imu(t0 + k / rate));
    return out;
  }
};

struct LidarSpec {
  int rings = 32;
  int columns = 360;
  double rate_hz = 10.0;
  double max_range = 60.0;
  double noise_sigma = 0.0;
  double fov_deg = 90.0;  ///< vertical, symmetric about the horizon
};

/// One sweep from `stamp`: column j at stamp + j / (columns · rate), with the
/// LiDAR pose pose(t) · T_body_lidar. Points in the lidar frame of their
/// own instant (as a real sensor), time_s since the stamp, labels 1 / 2.
template <class PoseFn>
sensors::Scan simulate_scan(const World& w, const PoseFn& pose, const Eigen::Isometry3d& T_body_lidar, double stamp,
                            const LidarSpec& spec, std::uint64_t seed, std::size_t index = 0) {
  sensors::Scan s;
  s.index = index;
  s.stamp = stamp;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int j = 0; j < spec.columns; ++j) {
    const double dt = j / (spec.columns * spec.rate_hz);
    const Eigen::Isometry3d T = pose(stamp + dt) * T_body_lidar;
    const double az = 2.0 * M_PI * j / spec.columns;
    for (int r = 0; r < spec.rings; ++r) {
      const double el = (-0.5 + (r + 0.5) / spec.rings) * spec.fov_deg * M_PI / 180.0;
      const Eigen::Vector3d d_l(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      std::uint8_t label = 0;
      double range = w.cast(T.translation(), T.linear() * d_l, spec.max_range, &label);
      if (!std::isfinite(range)) continue;
      if (spec.noise_sigma > 0.0) range += spec.noise_sigma * noise(rng);
      s.cloud.xyz.push_back((d_l * range).cast<float>());
      s.cloud.time_s.push_back(static_cast<float>(dt));
      s.cloud.ring.push_back(static_cast<std::uint16_t>(r));
      s.cloud.label.push_back(label);
    }
  }
  return s;
}

/// A typical mount: LiDAR 12 cm above the IMU, rotated 180° about z (like the Ouster sensor frame).
inline Eigen::Isometry3d test_T_body_lidar() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.02, -0.01, 0.12);
  return T;
}

}  // namespace georeg::odometry::test
