#pragma once
// Helpers shared by the geometry tests: seeded random values and central
// finite differences.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace georeg::geometry::test {

inline std::mt19937& rng() {
  static std::mt19937 gen(12345);
  return gen;
}
inline double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng()); }
inline double gauss(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng()); }
inline Eigen::Vector3d random_vector(double scale) {
  return Eigen::Vector3d(uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale));
}
inline Eigen::Vector3d random_unit() {
  Eigen::Vector3d v;
  do v = random_vector(1.0);
  while (v.norm() < 0.1 || v.norm() > 1.0);
  return v.normalized();
}
/// A rotation vector with the given angle [rad] and a random axis.
inline Eigen::Vector3d random_rotvec(double angle) { return angle * random_unit(); }
inline Eigen::Quaterniond random_quat() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(uniform(0.0, M_PI), random_unit()));
}

/// Central difference Jacobian of f: R^N -> R^M at 0 (f takes the increment).
template <int M, int N, class F>
Eigen::Matrix<double, M, N> numeric_jacobian(F f, double h = 1e-6) {
  Eigen::Matrix<double, M, N> J;
  for (int c = 0; c < N; ++c) {
    Eigen::Matrix<double, N, 1> d = Eigen::Matrix<double, N, 1>::Zero();
    d[c] = h;
    J.col(c) = (f(d) - f(-d)) / (2.0 * h);
  }
  return J;
}

}  // namespace georeg::geometry::test
