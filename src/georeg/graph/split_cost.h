#pragma once
// Two-time residuals (d_o, d_r, e_Delta; [P] III-E) with the chain rule split
// at the spline: a residual over the 4..8 knots of a KnotPair is
//   r = combine(window(knots_a, u_a), window(knots_b, u_b), extra),
// so AutoDiff differentiates each window over its own 4 knots (28 partials)
// and combine() over the window outputs (2 W + E partials) instead of one
// pass over all 35..62 knot coordinates (+ extra). The Jacobian is the same
// ambient one as ceres::AutoDiffCostFunction on F::operator() (the knot
// manifold is applied by Ceres afterwards), only cheaper:
//   dr/dk_j = sum over windows w containing k_j of dr/dw * dw/dk_j.
// F provides kResiduals, kWindowSize W, kExtraSize E, slots_a/slots_b, u_a/u_b,
// window<T>(const T* const k[4], double u, T* out) and
// combine<T>(const T* wa, const T* wb, const T* extra, T* residual).
#include <ceres/cost_function.h>
#include <ceres/jet.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>

#include "georeg/geometry/b_spline.h"

namespace georeg::graph {

/// combine() of F over [w_a (W), w_b (W), extra (E)] with AutoDiff: the
/// residual and its Jacobian dr/d[w_a, w_b, extra] (R x (2 W + E)). Shared by
/// SplitPairCost and AnalyticPairCost (analytic_pair_cost.h).
template <class F>
bool combine_with_jacobian(const F& f, const double* w_a, const double* w_b, const double* extra, double* residuals,
                           Eigen::Matrix<double, F::kResiduals, 2 * F::kWindowSize + F::kExtraSize,
                                         Eigen::RowMajor>& dr) {
  constexpr int R = F::kResiduals, W = F::kWindowSize, E = F::kExtraSize, NC = 2 * W + E;
  using JetC = ceres::Jet<double, NC>;
  JetC ca[W], cb[W];
  for (int r = 0; r < W; ++r) {
    ca[r] = JetC(w_a[r], r);
    cb[r] = JetC(w_b[r], W + r);
  }
  JetC ce[E > 0 ? E : 1];
  if constexpr (E > 0)
    for (int r = 0; r < E; ++r) ce[r] = JetC(extra[r], 2 * W + r);
  JetC res[R];
  if (!f.combine(ca, cb, E > 0 ? ce : nullptr, res)) return false;
  for (int r = 0; r < R; ++r) {
    residuals[r] = res[r].a;
    dr.row(r) = res[r].v.transpose();
  }
  return true;
}

template <class F>
class SplitPairCost final : public ceres::CostFunction {
 public:
  static constexpr int R = F::kResiduals;
  static constexpr int W = F::kWindowSize;
  static constexpr int E = F::kExtraSize;
  static constexpr int K = geometry::kKnotSize;
  static constexpr int NW = geometry::kSplineOrder * K;  ///< partials of one window
  static constexpr int NC = 2 * W + E;                   ///< partials of combine()

  /// Blocks: num_knots knots (4..8), then the extra block of size E if E > 0.
  SplitPairCost(const F& f, int num_knots) : f_(f), num_knots_(num_knots) {
    set_num_residuals(R);
    for (int i = 0; i < num_knots; ++i) mutable_parameter_block_sizes()->push_back(K);
    if constexpr (E > 0) mutable_parameter_block_sizes()->push_back(E);
  }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const double* extra = E > 0 ? p[num_knots_] : nullptr;
    if (jacobians == nullptr) {
      const double* ka[4];
      const double* kb[4];
      for (int j = 0; j < 4; ++j) {
        ka[j] = p[f_.slots_a[j]];
        kb[j] = p[f_.slots_b[j]];
      }
      double wa[W], wb[W];
      return f_.window(ka, f_.u_a, wa) && f_.window(kb, f_.u_b, wb) && f_.combine(wa, wb, extra, residuals);
    }

    // Windows: outputs and their 28 partials w.r.t. the window's knots.
    using JetW = ceres::Jet<double, NW>;
    Eigen::Matrix<double, W, 1> wv[2];
    Eigen::Matrix<double, W, NW, Eigen::RowMajor> dw[2];
    for (int s = 0; s < 2; ++s) {
      const std::array<int, 4>& slots = s == 0 ? f_.slots_a : f_.slots_b;
      JetW kj[4][K];
      const JetW* kp[4];
      for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < K; ++i) kj[j][i] = JetW(p[slots[j]][i], K * j + i);
        kp[j] = kj[j];
      }
      JetW out[W];
      if (!f_.window(kp, s == 0 ? f_.u_a : f_.u_b, out)) return false;
      for (int r = 0; r < W; ++r) {
        wv[s][r] = out[r].a;
        dw[s].row(r) = out[r].v.transpose();
      }
    }

    // combine() over [w_a, w_b, extra].
    Eigen::Matrix<double, R, NC, Eigen::RowMajor> dr;
    if (!combine_with_jacobian(f_, wv[0].data(), wv[1].data(), extra, residuals, dr)) return false;

    // Chain rule into the knot blocks (a knot shared by both windows sums both terms).
    using BlockJ = Eigen::Map<Eigen::Matrix<double, R, K, Eigen::RowMajor>>;
    for (int b = 0; b < num_knots_; ++b)
      if (jacobians[b] != nullptr) BlockJ(jacobians[b]).setZero();
    for (int s = 0; s < 2; ++s) {
      const std::array<int, 4>& slots = s == 0 ? f_.slots_a : f_.slots_b;
      const Eigen::Matrix<double, R, W> dr_dw = dr.template block<R, W>(0, s * W);
      for (int j = 0; j < 4; ++j) {
        double* J = jacobians[slots[j]];
        if (J != nullptr) BlockJ(J).noalias() += dr_dw * dw[s].template block<W, K>(0, K * j);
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
};

/// Split-Jacobian cost of a two-time functor over the knots of a KnotPair
/// (4..8, then F's extra block); nullptr for another count.
template <class F>
ceres::CostFunction* make_split_pair_cost(const F& f, std::size_t num_knots) {
  if (num_knots < 4 || num_knots > 8) return nullptr;
  return new SplitPairCost<F>(f, static_cast<int>(num_knots));
}

}  // namespace georeg::graph
