#include "georeg/surfel/factor.h"

#include <cmath>

namespace georeg::surfel {
namespace {
Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}
}  // namespace

Matrix36d surfel_jacobian(const Eigen::Isometry3d& T, const Eigen::Vector3d& mu_s) {
  const Eigen::Matrix3d R = T.linear();
  Matrix36d J;
  J.leftCols<3>() = R;                  // ∂r/∂ρ
  J.rightCols<3>() = -R * hat(mu_s);    // ∂r/∂φ
  return J;
}

SurfelFactor linearize_factor(const Eigen::Isometry3d& T, const Eigen::Vector3d& mu_s,
                              const Eigen::Matrix3d& cov_s, const Eigen::Vector3d& mu_m,
                              const Eigen::Matrix3d& cov_m) {
  SurfelFactor f;
  f.r = surfel_residual(T, mu_s, mu_m);
  f.J = surfel_jacobian(T, mu_s);
  f.W = surfel_combined_covariance(T.linear(), cov_s, cov_m).inverse();
  return f;
}

Eigen::Isometry3d retract(const Eigen::Isometry3d& T, const Vector6d& delta) {
  // Exp([ρ; φ]) = (Exp_SO3(φ), J_l(φ) ρ) (Barfoot eq. 7.86; Taylor series near 0).
  const Eigen::Vector3d rho = delta.head<3>(), phi = delta.tail<3>();
  const double th2 = phi.squaredNorm();
  const Eigen::Matrix3d P = hat(phi);
  double c1, c2;  // (1 − cos θ)/θ², (θ − sin θ)/θ³
  Eigen::Matrix3d R;
  if (th2 < 1e-8) {
    c1 = 0.5 - th2 / 24.0;
    c2 = 1.0 / 6.0 - th2 / 120.0;
    R = Eigen::Matrix3d::Identity() + (1.0 - th2 / 6.0) * P + c1 * P * P;
  } else {
    const double th = std::sqrt(th2);
    c1 = (1.0 - std::cos(th)) / th2;
    c2 = (th - std::sin(th)) / (th2 * th);
    R = Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
  }
  const Eigen::Matrix3d Jl = Eigen::Matrix3d::Identity() + c1 * P + c2 * P * P;
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = R;
  D.translation() = Jl * rho;
  Eigen::Isometry3d out = T * D;
  // Re-orthonormalise the rotation so that long chains of updates stay in SO(3).
  out.linear() = Eigen::Quaterniond(out.linear()).normalized().toRotationMatrix();
  return out;
}

}  // namespace georeg::surfel
