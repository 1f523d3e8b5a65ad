#include "georeg/odometry/relative_covariance.h"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace georeg::odometry {

surfel::Matrix6d relative_pose_covariance(const surfel::Matrix6d& H_in, const CovarianceConfig& c) {
  constexpr double kDeg = M_PI / 180.0;
  const double st = c.unobserved_sigma_translation_m, sr = c.unobserved_sigma_rotation_deg * kDeg;
  const surfel::Matrix6d H = 0.5 * (H_in + H_in.transpose());
  surfel::Matrix6d cov = surfel::Matrix6d::Zero();
  Eigen::SelfAdjointEigenSolver<surfel::Matrix6d> es(H);
  const auto& lambda = es.eigenvalues();
  const double lmax = lambda.maxCoeff();
  for (int k = 0; k < 6; ++k) {
    const surfel::Vector6d u = es.eigenvectors().col(k);
    if (lmax > 0.0 && std::isfinite(lambda[k]) && lambda[k] > c.observable_ratio * lmax) {
      cov += (c.scale / lambda[k]) * u * u.transpose();
    } else {
      // Unobserved: variance by how much of the direction is translation vs rotation.
      const double var = u.head<3>().squaredNorm() * st * st + u.tail<3>().squaredNorm() * sr * sr;
      cov += var * u * u.transpose();
    }
  }
  const double ft = c.min_sigma_translation_m, fr = c.min_sigma_rotation_deg * kDeg;
  cov.diagonal().head<3>().array() += ft * ft;
  cov.diagonal().tail<3>().array() += fr * fr;
  return 0.5 * (cov + cov.transpose());
}

}  // namespace georeg::odometry
