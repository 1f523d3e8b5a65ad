#pragma once
// Two-time residuals (d_o, d_r, e_Delta; [P] III-E) with analytic window
// Jacobians: like SplitPairCost (split_cost.h) r = combine(w_a, w_b, extra),
// but each window's Jacobian over its 4 knots comes from the spline's
// closed-form Jacobians (analytic_window.h) instead of a 28-partial Jet pass;
// only combine() (over 2 W + E window outputs) is AutoDiff, or closed form
// when F has combine_analytic() (e_Delta, see ImuCost). The knot blocks'
// Jacobians are "ambient" in the sense of analytic_window.h: exact after
// Ceres multiplies them by the knot manifold's PlusJacobian.
// F: as for SplitPairCost, with kWindowSize 7 (pose) or 10 (pose + velocity).
#include <ceres/cost_function.h>
#include <ceres/jet.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>

#include "georeg/geometry/b_spline.h"
#include "georeg/graph/analytic_window.h"
#include "georeg/graph/split_cost.h"

namespace georeg::graph {

template <class F>
class AnalyticPairCost final : public ceres::CostFunction {
 public:
  static constexpr int R = F::kResiduals;
  static constexpr int W = F::kWindowSize;
  static constexpr int E = F::kExtraSize;
  static constexpr int K = geometry::kKnotSize;
  static constexpr int NC = 2 * W + E;
  static_assert(W == 7 || W == 10, "windows are a pose [q, p] or a pose and a velocity [q, p, v]");

  /// Blocks: num_knots knots (4..8), then the extra block of size E if E > 0.
  AnalyticPairCost(const F& f, int num_knots, double knot_dt) : f_(f), num_knots_(num_knots), knot_dt_(knot_dt) {
    set_num_residuals(R);
    for (int i = 0; i < num_knots; ++i) mutable_parameter_block_sizes()->push_back(K);
    if constexpr (E > 0) mutable_parameter_block_sizes()->push_back(E);
  }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const double* extra = E > 0 ? p[num_knots_] : nullptr;
    const std::array<int, 4>* slots[2] = {&f_.slots_a, &f_.slots_b};
    const double us[2] = {f_.u_a, f_.u_b};
    if (jacobians == nullptr) {
      double w[2][W];
      for (int s = 0; s < 2; ++s) {
        const double* k[4];
        for (int j = 0; j < 4; ++j) k[j] = p[(*slots[s])[j]];
        if (!f_.window(k, us[s], w[s])) return false;
      }
      return f_.combine(w[0], w[1], extra, residuals);
    }

    double w[2][W];
    WindowJacobian dw[2];
    for (int s = 0; s < 2; ++s) {
      const double* k[4];
      for (int j = 0; j < 4; ++j) k[j] = p[(*slots[s])[j]];
      window_with_jacobian(k, us[s], knot_dt_, W == 10, w[s], dw[s]);
    }

    using BlockJ = Eigen::Map<Eigen::Matrix<double, R, K, Eigen::RowMajor>>;
    for (int b = 0; b < num_knots_; ++b)
      if (jacobians[b] != nullptr) BlockJ(jacobians[b]).setZero();

    if constexpr (requires { F::kAnalyticColumns; }) {
      // combine() in closed form: columns [phi_a, p_a, v_a, phi_b, p_b, v_b, extra].
      static_assert(W == 10 && F::kAnalyticColumns == 18 + E, "analytic combine of pose + velocity windows");
      Eigen::Matrix<double, R, F::kAnalyticColumns, Eigen::RowMajor> dc;
      if (!f_.combine_analytic(w[0], w[1], extra, residuals, dc)) return false;
      for (int s = 0; s < 2; ++s) {
        for (int j = 0; j < 4; ++j) {
          double* Jp = jacobians[(*slots[s])[j]];
          if (Jp == nullptr) continue;
          BlockJ J(Jp);
          J.template block<R, 4>(0, 0).noalias() += dc.template block<R, 3>(0, 9 * s) * dw[s].drot[j];
          J.template block<R, 3>(0, 4) +=
              dw[s].wp[j] * dc.template block<R, 3>(0, 9 * s + 3) + dw[s].wv[j] * dc.template block<R, 3>(0, 9 * s + 6);
        }
      }
      if constexpr (E > 0) {
        if (jacobians[num_knots_] != nullptr) {
          Eigen::Map<Eigen::Matrix<double, R, E, Eigen::RowMajor>> J_extra{jacobians[num_knots_]};
          J_extra = dc.template block<R, E>(0, 18);
        }
      }
      return true;
    }

    // combine() over [w_a, w_b, extra] with AutoDiff.
    Eigen::Matrix<double, R, NC, Eigen::RowMajor> dr;
    if (!combine_with_jacobian(f_, w[0], w[1], extra, residuals, dr)) return false;

    // Chain rule into the knot blocks (a knot shared by both windows sums both terms).
    for (int s = 0; s < 2; ++s) {
      const auto dr_dq = dr.template block<R, 4>(0, s * W);
      const auto dr_dp = dr.template block<R, 3>(0, s * W + 4);
      for (int j = 0; j < 4; ++j) {
        double* Jp = jacobians[(*slots[s])[j]];
        if (Jp == nullptr) continue;
        BlockJ J(Jp);
        J.template block<R, 4>(0, 0).noalias() += dr_dq * dw[s].dq[j];
        J.template block<R, 3>(0, 4) += dw[s].wp[j] * dr_dp;
        if constexpr (W == 10) J.template block<R, 3>(0, 4) += dw[s].wv[j] * dr.template block<R, 3>(0, s * W + 7);
      }
    }
    if constexpr (E > 0) {
      if (jacobians[num_knots_] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, R, E, Eigen::RowMajor>> J_extra{jacobians[num_knots_]};
        J_extra = dr.template block<R, E>(0, 2 * W);
      }
    }
    return true;
  }

 private:
  F f_;
  int num_knots_;
  double knot_dt_;
};

/// Analytic-window cost of a two-time functor over the knots of a KnotPair
/// (4..8, then F's extra block); nullptr for another count.
template <class F>
ceres::CostFunction* make_analytic_pair_cost(const F& f, std::size_t num_knots, double knot_dt) {
  if (num_knots < 4 || num_knots > 8) return nullptr;
  return new AnalyticPairCost<F>(f, static_cast<int>(num_knots), knot_dt);
}

}  // namespace georeg::graph
