#include "georeg/surfel/optimizer.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "georeg/surfel/factor.h"
#include "georeg/surfel/reduction.h"

namespace georeg::surfel {
namespace {
constexpr double kDampingFloor = 1e-9;  // D floor, relative to max diag(H)
}

LevelOptimization optimize_level(const std::vector<Surfel>& scene, const SurfelMap& model,
                                 std::size_t level, const Eigen::Isometry3d& T_init,
                                 const AssociationConfig& acfg, const RobustKernelConfig& kernel,
                                 const LevenbergMarquardtConfig& lm,
                                 std::size_t min_associations, const PlaneBalanceConfig& balance) {
  LevelOptimization out;
  out.T_model_scene = T_init;
  const auto& ms = model.surfels(level);
  double lambda = -1.0;
  std::vector<Association> assoc;     // as associated: H and final_associations (the information)
  std::vector<Association> balanced;  // the LM's pairs: plane-balanced weights (plane_balance.h)
  const bool balancing = balance.exponent > 0.0;
  // H at the final pose from the last association set (the last step is tiny
  // at convergence, so no fresh association is needed).
  auto finish = [&](bool converged) {
    out.converged = converged;
    if (out.iterations > 0) {
      const LinearSystem fin = linearize(scene, ms, assoc, out.T_model_scene, kernel);
      out.H = fin.H;
      out.cost = fin.cost;
      out.final_associations = std::move(assoc);
    }
    return out;
  };
  for (int it = 0; it < lm.max_iterations; ++it) {
    std::vector<Association> next = associate(scene, model, level, out.T_model_scene, acfg);
    if (next.size() < std::max<std::size_t>(min_associations, 1)) {
      if (out.iterations == 0) out.associations = next.size();
      return finish(false);  // keeps the previous association set for H
    }
    assoc = std::move(next);
    out.associations = assoc.size();
    if (balancing) {
      balanced = assoc;
      balance_planes(balanced, ms, balance);
    }
    const std::vector<Association>& pairs = balancing ? balanced : assoc;
    const LinearSystem sys = linearize(scene, ms, pairs, out.T_model_scene, kernel);
    out.cost = sys.cost;
    const Vector6d diag = sys.H.diagonal();
    const double max_diag = diag.maxCoeff();
    if (!(max_diag > 0.0)) return finish(false);
    const Vector6d D = diag.cwiseMax(kDampingFloor * max_diag);
    if (lambda < 0.0) lambda = lm.initial_lambda;
    ++out.iterations;
    bool accepted = false;
    Vector6d delta = Vector6d::Zero();
    double new_cost = sys.cost;
    for (int k = 0; k < lm.max_lambda_tries; ++k) {
      Matrix6d A = sys.H;
      A.diagonal() += lambda * D;
      delta = -A.ldlt().solve(sys.b);
      if (!delta.allFinite()) {
        lambda *= lm.lambda_up;
        continue;
      }
      const Eigen::Isometry3d T_try = retract(out.T_model_scene, delta);
      new_cost = evaluate_cost(scene, ms, pairs, T_try, kernel);
      if (new_cost <= sys.cost) {
        out.T_model_scene = T_try;
        out.cost = new_cost;
        lambda = std::max(lambda * lm.lambda_down, 1e-12);
        accepted = true;
        break;
      }
      lambda *= lm.lambda_up;
    }
    if (!accepted) return finish(true);  // no damped step lowers the cost: at a minimum
    const double cell = model.cell_size(level);
    const bool small_step = delta.head<3>().norm() < lm.step_tolerance_translation * cell &&
                            delta.tail<3>().norm() < lm.step_tolerance_rotation_rad_per_m * cell;
    const bool small_change =
        sys.cost - new_cost <= lm.min_relative_cost_change * std::max(sys.cost, 1e-300);
    if (small_step || small_change) return finish(true);
  }
  return finish(false);
}

}  // namespace georeg::surfel
