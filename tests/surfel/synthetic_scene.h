#pragma once
// Synthetic planar scenes for the surfel tests and benchmarks: rectangles
// (ground, walls, roofs) sampled uniformly with a given density and Gaussian
// noise along the normal. Deterministic for a given seed.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

namespace georeg::surfel::testing {

/// Rectangle origin + [0,1]·u + [0,1]·v (u, v edge vectors, not necessarily orthogonal).
struct Rect {
  Eigen::Vector3d origin, u, v;
  double area() const { return u.cross(v).norm(); }
};

inline void sample_rect(const Rect& r, double density_per_m2, double sigma, std::mt19937& rng,
                        std::vector<Eigen::Vector3d>& out) {
  const auto n = static_cast<std::size_t>(std::llround(r.area() * density_per_m2));
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  const Eigen::Vector3d nrm = r.u.cross(r.v).normalized();
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(r.origin + U(rng) * r.u + U(rng) * r.v + sigma * N(rng) * nrm);
}

/// A box building: 4 walls of height h and a flat roof, footprint w × d, yaw
/// about its corner `c` (on the ground).
inline std::vector<Rect> box_building(const Eigen::Vector3d& c, double w, double d, double h,
                                      double yaw) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d ex = R * Eigen::Vector3d(w, 0, 0), ey = R * Eigen::Vector3d(0, d, 0);
  const Eigen::Vector3d ez(0, 0, h);
  return {{c, ex, ez}, {c + ex, ey, ez}, {c + ex + ey, -ex, ez}, {c + ey, -ey, ez},
          {c + ez, ex, ey}};
}

/// A gable roof building (walls + two sloped roof planes).
inline std::vector<Rect> gable_building(const Eigen::Vector3d& c, double w, double d, double h,
                                        double ridge, double yaw) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d ex = R * Eigen::Vector3d(w, 0, 0), ey = R * Eigen::Vector3d(0, d, 0);
  const Eigen::Vector3d ez(0, 0, h), er(0, 0, ridge);
  std::vector<Rect> r = {{c, ex, ez}, {c + ex, ey, ez}, {c + ex + ey, -ex, ez}, {c + ey, -ey, ez}};
  r.push_back({c + ez, ex, 0.5 * ey + er});
  r.push_back({c + ez + ey, ex, -0.5 * ey + er});
  return r;
}

/// A small "city block": ground square of half-size `half` and a few
/// buildings with different yaws and heights (well-constrained in 6 DoF).
inline std::vector<Rect> city_block(double half = 20.0) {
  std::vector<Rect> rects = {{Eigen::Vector3d(-half, -half, 0), Eigen::Vector3d(2 * half, 0, 0),
                              Eigen::Vector3d(0, 2 * half, 0)}};
  auto add = [&](const std::vector<Rect>& b) { rects.insert(rects.end(), b.begin(), b.end()); };
  add(box_building({-15, -12, 0}, 10, 7, 9, 0.0));
  add(gable_building({4, -14, 0}, 9, 8, 6, 3, 0.5));
  add(box_building({-8, 6, 0}, 6, 12, 14, -0.3));
  add(gable_building({8, 8, 0}, 8, 6, 5, 2.5, 1.2));
  return rects;
}

inline std::vector<Eigen::Vector3d> sample(const std::vector<Rect>& rects, double density,
                                           double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> pts;
  for (const Rect& r : rects) sample_rect(r, density, sigma, rng, pts);
  return pts;
}

inline std::vector<Eigen::Vector3f> to_float(const std::vector<Eigen::Vector3d>& p) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(p.size());
  for (const auto& q : p) out.push_back(q.cast<float>());
  return out;
}

/// Transform from translation [m] and roll/pitch/yaw [deg].
inline Eigen::Isometry3d make_pose(const Eigen::Vector3d& t, double roll_deg, double pitch_deg,
                                   double yaw_deg) {
  const double d2r = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * d2r, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_deg * d2r, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_deg * d2r, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

inline double rotation_error_deg(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return Eigen::AngleAxisd(A.linear().transpose() * B.linear()).angle() * 180.0 / M_PI;
}

}  // namespace georeg::surfel::testing
