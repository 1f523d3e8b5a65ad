#pragma once
// Shared fixtures of the flight-side simulator tests (trajectory, IMU, GNSS):
// analytic true trajectories and an analytic "city" of box buildings.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "georeg/geometry/b_spline.h"
#include "georeg/sim/trajectory_generator.h"

namespace georeg::sim::testing {

/// A spline whose knots are sampled from an analytic pose function.
inline TrueTrajectory analytic_trajectory(const std::function<geometry::SE3d(double)>& pose, double t0,
                                          double duration, double dt = 0.05) {
  const std::size_t n = static_cast<std::size_t>(std::ceil(duration / dt)) + 3;
  std::vector<geometry::SE3d> knots(n);
  for (std::size_t k = 0; k < n; ++k) knots[k] = pose(t0 + (static_cast<double>(k) - 1.0) * dt);
  for (std::size_t k = 1; k < n; ++k)
    if (knots[k].q.dot(knots[k - 1].q) < 0.0) knots[k].q.coeffs() = -knots[k].q.coeffs();
  return TrueTrajectory(geometry::CubicBSpline(t0, dt, knots));
}

/// A UAV circling at 3 m/s on a 15 m circle, climbing and descending, with
/// yaw along the track and a small roll oscillation: rich in every derivative.
inline TrueTrajectory circling_flight(double duration = 20.0) {
  return analytic_trajectory(
      [](double t) {
        const double w = 0.2, r = 15.0;
        const Eigen::Vector3d p(r * std::cos(w * t), r * std::sin(w * t), 10.0 + 0.8 * std::sin(0.5 * t));
        const double yaw = w * t + 0.5 * M_PI + 0.3 * std::sin(0.7 * t);
        const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(0.05 * std::sin(1.3 * t), Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(0.08 * std::sin(0.9 * t), Eigen::Vector3d::UnitX());
        return geometry::SE3d(q, p);
      },
      0.0, duration);
}

/// A straight flight along +x at `speed` [m/s], level, 10 m high.
inline TrueTrajectory straight_flight(double duration, double speed = 2.0) {
  return analytic_trajectory(
      [speed](double t) {
        return geometry::SE3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(speed * t, 0.0, 10.0));
      },
      0.0, duration);
}

/// Box buildings on flat ground at z = 0.
struct BoxCity {
  std::vector<Eigen::AlignedBox3d> boxes;
  Eigen::AlignedBox2d bounds;

  double top(double x, double y) const {
    double z = 0.0;
    for (const auto& b : boxes)
      if (x >= b.min().x() && x <= b.max().x() && y >= b.min().y() && y <= b.max().y()) z = std::max(z, b.max().z());
    return z;
  }
  double clearance(const Eigen::Vector3d& p, double radius) const {
    double d = std::min(radius, std::max(0.0, p.z()));  // ground plane
    for (const auto& b : boxes) d = std::min(d, std::sqrt(b.squaredExteriorDistance(p)));
    return d;
  }
  FlightEnvironment environment() const {
    FlightEnvironment env;
    env.bounds = bounds;
    env.ground_z = [](double, double) { return 0.0; };
    env.top_z = [this](double x, double y) { return top(x, y); };
    env.clearance = [this](const Eigen::Vector3d& p, double r) { return clearance(p, r); };
    return env;
  }
};

/// 3 x 3 blocks of 40 m with 16 m streets, 20 m tall, in a 200 m square.
inline BoxCity grid_city() {
  BoxCity c;
  c.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(200, 200));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double x0 = 24.0 + i * 56.0, y0 = 24.0 + j * 56.0;
      c.boxes.emplace_back(Eigen::Vector3d(x0, y0, 0.0), Eigen::Vector3d(x0 + 40.0, y0 + 40.0, 20.0));
    }
  return c;
}

}  // namespace georeg::sim::testing
