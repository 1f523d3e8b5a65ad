#pragma once
// Result of one surfel registration, and what its information matrix tells.
//
// information = H at the optimum (finest level used, last association set):
// by default the geometric (point-to-plane) information Σ ω J_jᵀ n nᵀ J_j / σ_n²
// of the model surfel normals (reduction.h geometric_information), else the
// D2D cost's Gauss-Newton Σ ω J_jᵀ W_j J_j; in the tangent space of the RIGHT perturbation
// T ← T·Exp(δ), δ = [ρ; φ] (translation first, scene frame). Its inverse is
// the registration covariance (same frame/ordering; rotate the ρ block by R
// for map-frame axes). Scale: one unit-weight observation per surfel pair
// (× responsibility × robust weight), not per point.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

#include "georeg/surfel/types.h"

namespace georeg::surfel {

struct LevelResult {
  double cell_size_m = 0.0;
  std::size_t scene_surfels = 0;
  std::size_t associations = 0;  ///< at the last iteration of the level
  int iterations = 0;            ///< LM iterations (re-associations) at this level
  double cost = 0.0;             ///< ½ Σ w ρ(e²) at the last accepted step
  bool converged = false;        ///< stopped by step size / cost change / no descent
  bool skipped = false;          ///< too few associations: the level did not move T
};

struct RegistrationResult {
  Eigen::Isometry3d T_model_scene = Eigen::Isometry3d::Identity();
  bool converged = false;          ///< the finest level used converged
  int iterations = 0;              ///< LM iterations over all levels
  double final_cost = 0.0;         ///< cost at T_model_scene (finest level used)
  std::size_t num_associations = 0;  ///< associations at T_model_scene (finest level used)
  std::vector<LevelResult> levels;   ///< coarse → fine
  Matrix6d information = Matrix6d::Zero();  ///< H at the optimum (see file comment)
};

/// Marginal information of the translation: the Schur complement
/// S = H_ρρ − H_ρφ H_φφ⁺ H_φρ (pseudo-inverse: directions H does not see at all
/// stay unconstrained). S⁻¹ is the marginal translational covariance.
Eigen::Matrix3d translational_information(const Matrix6d& H);

/// Condition number κ of the translational covariance block, ([P] III-D
/// slippage test): λ_max(S)/λ_min(S); +∞ when a translational direction is
/// unconstrained (λ_min ≤ 0 or below 1e-12·λ_max), or when H is zero.
double translational_condition_number(const Matrix6d& H);

/// Covariance H⁻¹ (pseudo-inverse on directions with eigenvalue ≤ 1e-12·λ_max).
Matrix6d registration_covariance(const Matrix6d& H);

}  // namespace georeg::surfel
