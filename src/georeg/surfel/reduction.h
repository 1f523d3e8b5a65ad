#pragma once
// Reduction of the surfel factors into the Gauss-Newton system (parallel,
// deterministic: tbb::parallel_deterministic_reduce with fixed grain).
//   e²_j = r_jᵀ W_j r_j,  ω_j = w_j ρ'(e²_j)                  (responsibility × IRLS weight)
//   H = Σ ω_j J_jᵀ W_j J_j,  b = Σ ω_j J_jᵀ W_j r_j,  cost = ½ Σ w_j ρ(e²_j)
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "georeg/surfel/association.h"
#include "georeg/surfel/robust_kernel.h"
#include "georeg/surfel/types.h"

namespace georeg::surfel {

struct LinearSystem {
  Matrix6d H = Matrix6d::Zero();
  Vector6d b = Vector6d::Zero();
  double cost = 0.0;
  std::size_t num_factors = 0;
};

/// H, b and cost at T_model_scene (right perturbation, δ = [ρ; φ]).
LinearSystem linearize(const std::vector<Surfel>& scene, const std::vector<Surfel>& model,
                       const std::vector<Association>& assoc, const Eigen::Isometry3d& T_model_scene,
                       const RobustKernelConfig& kernel);

/// Cost only (same associations and weights W_j), for the LM step test.
double evaluate_cost(const std::vector<Surfel>& scene, const std::vector<Surfel>& model,
                     const std::vector<Association>& assoc, const Eigen::Isometry3d& T_model_scene,
                     const RobustKernelConfig& kernel);

/// Geometric (point-to-plane) information matrix at T:
///   Σ ω_j J_jᵀ n_j n_jᵀ J_j / (n_jᵀ C_j n_j),   C_j = Σ_m + R Σ_s Rᵀ,
/// over the pairs where both surfels are planar (λ0 ≤ max_normal_ratio · λ1;
/// lines, blobs and L-shaped edge cells are left out) and their normals agree
/// within max_normal_angle_rad (n_j: the model surfel's normal; with
/// scene_has_shape = false, e.g. raw points as scene, only the model surfel
/// is checked). Only the
/// normal direction is an observation of the pose: along a surface the
/// surfel means merely sample the voxel grid (cell boundaries, partial
/// cells), so the D2D cost's curvature there is a discretisation artefact.
/// A plane then constrains one direction, a corridor two, a box all three
/// (Gelfand et al. 2003, geometrically stable sampling). ω_j = w_j ρ'(e²_j).
Matrix6d geometric_information(const std::vector<Surfel>& scene, const std::vector<Surfel>& model,
                               const std::vector<Association>& assoc,
                               const Eigen::Isometry3d& T_model_scene,
                               const RobustKernelConfig& kernel, double max_normal_ratio,
                               double max_normal_angle_rad, bool scene_has_shape = true);

}  // namespace georeg::surfel
