#pragma once
// Labelled synthetic clouds for the filter tests: surfaces sampled at
// LiDAR-like spacing with range-like noise. A ground plane, a building box
// (four walls, flat roof), tree crowns (scattered leaf points on trunks),
// people, cars and poles. Deterministic for a given seed.
#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <random>

#include "georeg/sensors/point_cloud.h"

namespace georeg::filter::test {

using sensors::Label;

class SceneBuilder {
 public:
  explicit SceneBuilder(std::uint64_t seed, double noise_m = 0.02) : rng_(seed), noise_(noise_m) {}

  sensors::PointCloud cloud;

  /// Rectangle spanned by origin + s*u + t*v, s,t in [0,1], points every `step` m.
  void rect(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double step, Label l) {
    const int nu = std::max(1, static_cast<int>(u.norm() / step)), nv = std::max(1, static_cast<int>(v.norm() / step));
    std::uniform_real_distribution<double> jit(-0.5, 0.5);
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j <= nv; ++j) {
        const double s = std::clamp((i + jit(rng_)) / nu, 0.0, 1.0), t = std::clamp((j + jit(rng_)) / nv, 0.0, 1.0);
        add(origin + s * u + t * v, l);
      }
  }
  /// Ground plane z = slope_x * x over [x0,x1] x [y0,y1].
  void ground(double x0, double x1, double y0, double y1, double step, double slope_x = 0.0) {
    std::uniform_real_distribution<double> jit(-0.5, 0.5);
    for (double x = x0; x <= x1; x += step)
      for (double y = y0; y <= y1; y += step) {
        const double px = x + step * jit(rng_), py = y + step * jit(rng_);
        add(Eigen::Vector3d(px, py, slope_x * px), Label::kGround);
      }
  }
  /// Axis-aligned box walls (+ top when `top`), base at z0, as `l`.
  void box(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double step, Label l, bool top = true) {
    const Eigen::Vector3d d = max - min;
    const Eigen::Vector3d ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
    rect(min, ex, ez, step, l);
    rect(min + ey, ex, ez, step, l);
    rect(min, ey, ez, step, l);
    rect(min + ex, ey, ez, step, l);
    if (top) rect(min + ez, ex, ey, step, l);
  }
  /// A tree: trunk (radius r_t to height h_t) and a crown of `n` scattered leaf points in a ball.
  void tree(const Eigen::Vector2d& at, double base_z, double trunk_h, double crown_r, int n) {
    std::uniform_real_distribution<double> u(-1.0, 1.0), a(0.0, 2.0 * 3.14159265358979);
    for (double z = 0; z < trunk_h; z += 0.1) {
      const double phi = a(rng_);
      add(Eigen::Vector3d(at.x() + 0.15 * std::cos(phi), at.y() + 0.15 * std::sin(phi), base_z + z), Label::kVegetation);
    }
    const Eigen::Vector3d c(at.x(), at.y(), base_z + trunk_h + crown_r);
    for (int k = 0; k < n;) {
      const Eigen::Vector3d d(u(rng_), u(rng_), u(rng_));
      if (d.squaredNorm() > 1.0) continue;
      add(c + crown_r * d, Label::kVegetation);
      ++k;
    }
  }
  void person(const Eigen::Vector2d& at, double base_z, double step) {
    box(Eigen::Vector3d(at.x() - 0.25, at.y() - 0.2, base_z), Eigen::Vector3d(at.x() + 0.25, at.y() + 0.2, base_z + 1.8),
        step, Label::kPerson);
  }
  void car(const Eigen::Vector2d& at, double base_z, double step) {
    box(Eigen::Vector3d(at.x() - 2.2, at.y() - 0.9, base_z + 0.2), Eigen::Vector3d(at.x() + 2.2, at.y() + 0.9, base_z + 1.5),
        step, Label::kVehicle);
  }
  void pole(const Eigen::Vector2d& at, double base_z, double h) {
    std::uniform_real_distribution<double> a(0.0, 2.0 * 3.14159265358979);
    for (double z = 0; z < h; z += 0.05) {
      const double phi = a(rng_);
      add(Eigen::Vector3d(at.x() + 0.08 * std::cos(phi), at.y() + 0.08 * std::sin(phi), base_z + z), Label::kOther);
    }
  }

  /// The standard test scene: 60 m x 60 m ground, a 20 x 12 x 9 m building,
  /// three trees, four people, two cars, two poles. `clutter` points are at
  /// least 15 % of the cloud, so keeping everything scores precision < 0.85.
  static sensors::PointCloud standard_scene(std::uint64_t seed) {
    SceneBuilder b(seed);
    b.ground(-30, 30, -30, 30, 0.25);
    b.box(Eigen::Vector3d(-5, 5, 0), Eigen::Vector3d(15, 17, 9), 0.2, Label::kBuilding);
    b.tree({-15, -10}, 0.0, 2.5, 3.0, 9000);
    b.tree({-12, 15}, 0.0, 3.0, 2.5, 7000);
    b.tree({18, -14}, 0.0, 2.0, 3.5, 11000);
    b.person({0, -5}, 0.0, 0.05);
    b.person({3, -8}, 0.0, 0.05);
    b.person({-8, 0}, 0.0, 0.05);
    b.person({10, -2}, 0.0, 0.05);
    b.car({-5, -18}, 0.0, 0.1);
    b.car({12, -20}, 0.0, 0.1);
    b.pole({5, 0}, 0.0, 5.0);
    b.pole({-20, 5}, 0.0, 6.0);
    return std::move(b.cloud);
  }

 private:
  void add(const Eigen::Vector3d& p, Label l) {
    std::normal_distribution<double> n(0.0, noise_);
    cloud.xyz.emplace_back((p + Eigen::Vector3d(n(rng_), n(rng_), n(rng_))).cast<float>());
    cloud.label.push_back(static_cast<std::uint8_t>(l));
  }
  std::mt19937_64 rng_;
  double noise_;
};

}  // namespace georeg::filter::test
