#pragma once
// Levenberg–Marquardt on SE(3) for one level (small_gicp-style optimizer):
// re-associate at the current pose, linearise (reduction.h), try damped
// steps δ = −(H + λ D)⁻¹ b (D = diag(H), floored) until the cost with the same
// associations decreases, update T ← T·Exp(δ), repeat.
// Stops when |ρ| and |φ| of the accepted step are below the thresholds
// (proportional to the cell size: a coarse level only has to bring the pose
// into the basin of the next finer one), when
// the relative cost decrease is below min_relative_cost_change, when no
// damped step decreases the cost (converged), or after max_iterations (not converged).
#include <Eigen/Geometry>

#include <vector>

#include "georeg/surfel/association.h"
#include "georeg/surfel/plane_balance.h"
#include "georeg/surfel/robust_kernel.h"
#include "georeg/surfel/surfel_map.h"
#include "georeg/surfel/types.h"

namespace georeg::surfel {

struct LevenbergMarquardtConfig {
  int max_iterations = 20;
  int max_lambda_tries = 10;
  double initial_lambda = 1e-6;
  double lambda_up = 10.0;
  double lambda_down = 0.1;
  double step_tolerance_translation = 1e-3;
  double step_tolerance_rotation_rad_per_m = 1e-4;
  double min_relative_cost_change = 1e-7;
};

template <class V>
void describe(V& v, LevenbergMarquardtConfig& c) {
  v.field("max_iterations", c.max_iterations,
          "LM iterations (re-associations) per level").range(1, 10000);
  v.field("max_lambda_tries", c.max_lambda_tries,
          "damped steps tried per iteration before declaring a minimum").range(1, 100);
  v.field("initial_lambda", c.initial_lambda, "initial damping, relative to diag(H)").range(0.0, 1e6);
  v.field("lambda_up", c.lambda_up, "damping factor after a rejected step").range(1.0, 1e6);
  v.field("lambda_down", c.lambda_down, "damping factor after an accepted step").range(1e-6, 1.0);
  v.field("step_tolerance_translation", c.step_tolerance_translation,
          "converged when the step's translation is below this fraction of the level's cell "
          "size (4 mm at 4 m, 0.5 mm at 0.5 m) ...").range(0.0, 1.0);
  v.field("step_tolerance_rotation_rad_per_m", c.step_tolerance_rotation_rad_per_m,
          "... and its rotation below this times the cell size [rad/m] (1e-4 rad at 1 m)")
      .range(0.0, 1.0);
  v.field("min_relative_cost_change", c.min_relative_cost_change,
          "converged when an accepted step lowers the cost by less than this fraction")
      .range(0.0, 1.0);
}

struct LevelOptimization {
  Eigen::Isometry3d T_model_scene = Eigen::Isometry3d::Identity();
  int iterations = 0;
  bool converged = false;
  double cost = 0.0;               ///< at T_model_scene, last association set
  std::size_t associations = 0;    ///< size of the last association set
  Matrix6d H = Matrix6d::Zero();   ///< Gauss-Newton H at T_model_scene, last association set
  std::vector<Association> final_associations;  ///< the last association set
};

/// LM over one level: scene surfels (scene frame) against model.surfels(model_level).
/// Returns T unchanged (converged = false, iterations = 0) when fewer than
/// min_associations pairs exist at T_init.
LevelOptimization optimize_level(const std::vector<Surfel>& scene, const SurfelMap& model,
                                 std::size_t model_level, const Eigen::Isometry3d& T_init,
                                 const AssociationConfig& association,
                                 const RobustKernelConfig& kernel,
                                 const LevenbergMarquardtConfig& lm, std::size_t min_associations,
                                 const PlaneBalanceConfig& balance = {});

}  // namespace georeg::surfel
