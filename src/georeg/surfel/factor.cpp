#include "georeg/surfel/factor.h"

#include "georeg/geometry/se3.h"
#include "georeg/geometry/so3.h"

namespace georeg::surfel {

Matrix36d surfel_jacobian(const Eigen::Isometry3d& T, const Eigen::Vector3d& mu_s) {
  const Eigen::Matrix3d R = T.linear();
  Matrix36d J;
  J.leftCols<3>() = R;                                        // ∂r/∂ρ
  J.rightCols<3>() = -R * geometry::so3::hat(mu_s);           // ∂r/∂φ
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
  // T · Exp([ρ; φ]) on SE(3) (geometry/se3.h), composed as unit quaternions so
  // that long chains of updates stay in SO(3).
  const geometry::SE3d X(Eigen::Quaterniond(T.linear()).normalized(), T.translation());
  const geometry::SE3d Y = (X * geometry::se3::exp<double>(delta)).normalized();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Y.rotation_matrix();
  out.translation() = Y.t;
  return out;
}

}  // namespace georeg::surfel
