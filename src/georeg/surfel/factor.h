#pragma once
// Surfel-to-surfel factor (distribution-to-distribution, MARS / D2D-NDT / GICP).
//
//   r(T) = T·μ_s − μ_m                        (scene surfel mean mapped into the model frame)
//   W    = (Σ_m + R Σ_s Rᵀ)⁻¹                 (regularised covariances, fixed per linearisation)
//   e²   = rᵀ W r                             (squared Mahalanobis distance)
//
// Perturbation: on the RIGHT, T ← T · Exp(δ), δ = [ρ; φ] (translation first,
// in the scene frame; georeg convention, see geometry/se3.h). At δ = 0:
//   ∂r/∂ρ = R,   ∂r/∂φ = −R [μ_s]×.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "georeg/surfel/types.h"

namespace georeg::surfel {

/// r = T·μ_s − μ_m [m].
inline Eigen::Vector3d surfel_residual(const Eigen::Isometry3d& T, const Eigen::Vector3d& mu_s,
                                       const Eigen::Vector3d& mu_m) {
  return T * mu_s - mu_m;
}

/// ∂r/∂δ at δ = 0 for T ← T·Exp(δ), δ = [ρ; φ].
Matrix36d surfel_jacobian(const Eigen::Isometry3d& T, const Eigen::Vector3d& mu_s);

/// Combined covariance C = Σ_m + R Σ_s Rᵀ [m²].
inline Eigen::Matrix3d surfel_combined_covariance(const Eigen::Matrix3d& R,
                                                  const Eigen::Matrix3d& cov_s,
                                                  const Eigen::Matrix3d& cov_m) {
  return cov_m + R * cov_s * R.transpose();
}

/// One surfel pair linearised at T: residual r, Jacobian J, weight W = C⁻¹.
struct SurfelFactor {
  Eigen::Vector3d r;
  Matrix36d J;
  Eigen::Matrix3d W;
  /// e² = rᵀ W r.
  double squared_mahalanobis() const { return r.dot(W * r); }
};

/// Linearises the factor of scene surfel (μ_s, Σ_s) against model surfel (μ_m, Σ_m) at T.
SurfelFactor linearize_factor(const Eigen::Isometry3d& T, const Eigen::Vector3d& mu_s,
                              const Eigen::Matrix3d& cov_s, const Eigen::Vector3d& mu_m,
                              const Eigen::Matrix3d& cov_m);

/// Pose update T·Exp(δ), δ = [ρ; φ] (SE(3) exponential).
Eigen::Isometry3d retract(const Eigen::Isometry3d& T, const Vector6d& delta);

}  // namespace georeg::surfel
