#pragma once
// Small Ceres cost functors of the spline pose graph ([P] III-E), AutoDiff on
// the templated spline evaluation of geometry/b_spline.h. Every functor gets
// its parameter blocks as one array `p` (knots first, 7 doubles each
// [qx qy qz qw x y z], then the extra blocks named in its comment) and writes
// the whitened residual U d, U^T U = Sigma^-1 (square-root information).
// Build them with make_cost() below, which expands the runtime knot count
// into a fixed-size ceres::AutoDiffCostFunction.
#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <tuple>
#include <utility>

#include "georeg/geometry/b_spline.h"
#include "georeg/geometry/se3.h"
#include "georeg/graph/knot_window.h"
#include "georeg/sensors/imu_preintegration.h"

namespace georeg::graph {

inline constexpr int kAnchorSize = 7;  ///< T_a as [qx qy qz qw x y z]
inline constexpr int kBiasSize = 6;    ///< [omega_b (gyro, rad/s), alpha_b (accel, m/s^2)]

namespace detail {
template <class T>
geometry::SE3<T> pose_at(const T* const* p, const std::array<int, 4>& slots, double u) {
  const T* k[4] = {p[slots[0]], p[slots[1]], p[slots[2]], p[slots[3]]};
  return geometry::spline_pose<T>(k, T(u));
}
}  // namespace detail

/// [P] eq. d_a = Log(T_abs^-1 T_a T_X(t)) in R^6. Blocks: 4 knots, T_a.
struct AbsolutePoseCost {
  static constexpr int kResiduals = 6;
  double u = 0.0;
  geometry::SE3d T_abs_inv;
  Eigen::Matrix<double, 6, 6> sqrt_information = Eigen::Matrix<double, 6, 6>::Identity();

  template <class T>
  bool operator()(const T* const* p, T* residual) const {
    const geometry::SE3<T> T_X = detail::pose_at(p, {0, 1, 2, 3}, u);
    const geometry::SE3<T> T_a = geometry::SE3<T>::from_array(p[4]);
    const geometry::Vec6<T> d = geometry::se3::log(geometry::SE3<T>(T_abs_inv.cast<T>() * T_a * T_X));
    Eigen::Map<geometry::Vec6<T>> out(residual);
    out = sqrt_information.cast<T>() * d;
    return true;
  }
};

/// [P] eq. d_a,p = T_a p_X(t) - p_abs in R^3. Blocks: 4 knots, T_a.
struct AbsolutePositionCost {
  static constexpr int kResiduals = 3;
  double u = 0.0;
  Eigen::Vector3d p_abs = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();

  template <class T>
  bool operator()(const T* const* p, T* residual) const {
    const T* k[4] = {p[0], p[1], p[2], p[3]};
    const geometry::Vec3<T> p_X = geometry::spline_position<T>(k, T(u));
    const geometry::SE3<T> T_a = geometry::SE3<T>::from_array(p[4]);
    const geometry::Vec3<T> d = T_a * p_X - p_abs.cast<T>();
    Eigen::Map<geometry::Vec3<T>> out(residual);
    out = sqrt_information.cast<T>() * d;
    return true;
  }
};

/// [P] eq. d_o = Log(T_o^-1 T_X(t_k)^-1 T_X(t_s)) and d_r = Log(T_rel^-1 T_X(t_0)^-1 T_X(t_1)).
/// Blocks: the knots of the pair (4..8).
struct RelativePoseCost {
  static constexpr int kResiduals = 6;
  std::array<int, 4> slots_a{}, slots_b{};
  double u_a = 0.0, u_b = 0.0;
  geometry::SE3d T_meas_inv;
  Eigen::Matrix<double, 6, 6> sqrt_information = Eigen::Matrix<double, 6, 6>::Identity();

  // Split form (see split_cost.h): per-window outputs, then the residual of them.
  static constexpr int kWindowSize = 7;  ///< T_X(t) as [qx qy qz qw x y z]
  static constexpr int kExtraSize = 0;

  /// T_X(t) at one window from its 4 knots.
  template <class T>
  bool window(const T* const k[4], double u, T* out) const {
    geometry::spline_pose<T>(k, T(u)).to_array(out);
    return true;
  }
  /// U Log(T_meas^-1 T_X(t_a)^-1 T_X(t_b)) from the two window outputs.
  template <class T>
  bool combine(const T* wa, const T* wb, const T* /*extra*/, T* residual) const {
    const geometry::SE3<T> T_a = geometry::SE3<T>::from_array(wa);
    const geometry::SE3<T> T_b = geometry::SE3<T>::from_array(wb);
    const geometry::Vec6<T> d =
        geometry::se3::log(geometry::SE3<T>(T_meas_inv.cast<T>() * T_a.inverse() * T_b));
    Eigen::Map<geometry::Vec6<T>> out(residual);
    out = sqrt_information.cast<T>() * d;
    return true;
  }

  template <class T>
  bool operator()(const T* const* p, T* residual) const {
    const T* ka[4] = {p[slots_a[0]], p[slots_a[1]], p[slots_a[2]], p[slots_a[3]]};
    const T* kb[4] = {p[slots_b[0]], p[slots_b[1]], p[slots_b[2]], p[slots_b[3]]};
    T wa[kWindowSize], wb[kWindowSize];
    return window(ka, u_a, wa) && window(kb, u_b, wb) && combine<T>(wa, wb, nullptr, residual);
  }
};

/// e_Delta: preintegrated IMU between consecutive scans ([P] III-E, Basalt),
/// 9-D [p, R, v]. The states at t_i and t_j come from the spline: R, p from
/// T_X and the velocity v = dp_X/dt from its derivative (no separate velocity
/// states). Blocks: the knots of the pair (4..8), then the bias block [omega_b, alpha_b].
struct ImuCost {
  static constexpr int kResiduals = 9;
  std::array<int, 4> slots_a{}, slots_b{};
  double u_a = 0.0, u_b = 0.0, knot_dt = 0.1;
  int bias_block = 0;  ///< index of the bias block in p
  const sensors::ImuPreintegration* preintegration = nullptr;  ///< owned by the graph input
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.80665);
  Eigen::Matrix<double, 9, 9> sqrt_information = Eigen::Matrix<double, 9, 9>::Identity();

  // Split form (see split_cost.h): per-window outputs, then the residual of them.
  static constexpr int kWindowSize = 10;  ///< [qx qy qz qw x y z vx vy vz]
  static constexpr int kExtraSize = kBiasSize;

  /// R, p and v = dp_X/dt at one window from its 4 knots.
  template <class T>
  bool window(const T* const k[4], double u, T* out) const {
    geometry::spline_pose<T>(k, T(u)).to_array(out);
    Eigen::Map<geometry::Vec3<T>>(out + 7) = geometry::spline_linear_velocity_world<T>(k, T(u), knot_dt);
    return true;
  }
  /// U e_Delta from the two window outputs and the bias block.
  template <class T>
  bool combine(const T* wa, const T* wb, const T* b, T* residual) const {
    const geometry::SE3<T> X_i = geometry::SE3<T>::from_array(wa);
    const geometry::SE3<T> X_j = geometry::SE3<T>::from_array(wb);
    const geometry::Vec3<T> v_i(wa[7], wa[8], wa[9]), v_j(wb[7], wb[8], wb[9]);
    const geometry::Vec3<T> bg(b[0], b[1], b[2]), ba(b[3], b[4], b[5]);
    const Eigen::Matrix<T, 9, 1> r =
        preintegration->residual<T>(X_i.q, X_i.t, v_i, X_j.q, X_j.t, v_j, bg, ba, gravity);
    Eigen::Map<Eigen::Matrix<T, 9, 1>> out(residual);
    out = sqrt_information.cast<T>() * r;
    return true;
  }

  /// combine() with its Jacobian in closed form (Forster et al. TRO'17), the
  /// window rotations perturbed on the right (R <- R Exp(phi)). Columns of J:
  /// [phi_i, p_i, v_i, phi_j, p_j, v_j, omega_b, alpha_b] (3 each).
  static constexpr int kAnalyticColumns = 24;
  bool combine_analytic(const double* wa, const double* wb, const double* b, double* residual,
                        Eigen::Matrix<double, 9, kAnalyticColumns, Eigen::RowMajor>& J) const {
    using V3 = Eigen::Vector3d;
    using M3 = Eigen::Matrix3d;
    const sensors::ImuPreintegration& pi = *preintegration;
    const Eigen::Quaterniond R_i(wa[3], wa[0], wa[1], wa[2]), R_j(wb[3], wb[0], wb[1], wb[2]);
    const V3 p_i(wa[4], wa[5], wa[6]), v_i(wa[7], wa[8], wa[9]);
    const V3 p_j(wb[4], wb[5], wb[6]), v_j(wb[7], wb[8], wb[9]);
    const V3 dbg = V3(b[0], b[1], b[2]) - pi.bg0(), dba = V3(b[3], b[4], b[5]) - pi.ba0();
    const double dt = pi.dt();
    const V3 phi_bg = pi.dR_dbg() * dbg;
    const Eigen::Quaterniond dR_corr = pi.dR() * geometry::so3::exp(phi_bg);
    const M3 RiT = R_i.conjugate().toRotationMatrix();
    const V3 a = RiT * (p_j - p_i - v_i * dt - 0.5 * gravity * dt * dt);
    const V3 c = RiT * (v_j - v_i - gravity * dt);
    const Eigen::Quaterniond E = dR_corr.conjugate() * R_i.conjugate() * R_j;
    Eigen::Matrix<double, 9, 1> r;
    r.segment<3>(0) = a - (pi.dp() + pi.dp_dbg() * dbg + pi.dp_dba() * dba);
    r.segment<3>(3) = geometry::so3::log(E);
    r.segment<3>(6) = c - (pi.dv() + pi.dv_dbg() * dbg + pi.dv_dba() * dba);
    const M3 Jr_inv = geometry::so3::right_jacobian_inv(V3(r.segment<3>(3)));
    Eigen::Matrix<double, 9, kAnalyticColumns> D = Eigen::Matrix<double, 9, kAnalyticColumns>::Zero();
    // r_p = R_i^T (p_j - p_i - v_i dt - g dt^2 / 2) - dp_corr
    D.block<3, 3>(0, 0) = geometry::so3::hat(a);
    D.block<3, 3>(0, 3) = -RiT;
    D.block<3, 3>(0, 6) = -RiT * dt;
    D.block<3, 3>(0, 12) = RiT;
    D.block<3, 3>(0, 18) = -pi.dp_dbg();
    D.block<3, 3>(0, 21) = -pi.dp_dba();
    // r_R = Log(dR_corr^T R_i^T R_j)
    D.block<3, 3>(3, 0) = -Jr_inv * (R_j.conjugate() * R_i).toRotationMatrix();
    D.block<3, 3>(3, 9) = Jr_inv;
    D.block<3, 3>(3, 18) =
        -Jr_inv * E.conjugate().toRotationMatrix() * geometry::so3::right_jacobian(phi_bg) * pi.dR_dbg();
    // r_v = R_i^T (v_j - v_i - g dt) - dv_corr
    D.block<3, 3>(6, 0) = geometry::so3::hat(c);
    D.block<3, 3>(6, 6) = -RiT;
    D.block<3, 3>(6, 15) = RiT;
    D.block<3, 3>(6, 18) = -pi.dv_dbg();
    D.block<3, 3>(6, 21) = -pi.dv_dba();
    Eigen::Map<Eigen::Matrix<double, 9, 1>> out(residual);
    out = sqrt_information * r;
    J = sqrt_information * D;
    return true;
  }

  template <class T>
  bool operator()(const T* const* p, T* residual) const {
    const T* ka[4] = {p[slots_a[0]], p[slots_a[1]], p[slots_a[2]], p[slots_a[3]]};
    const T* kb[4] = {p[slots_b[0]], p[slots_b[1]], p[slots_b[2]], p[slots_b[3]]};
    T wa[kWindowSize], wb[kWindowSize];
    return window(ka, u_a, wa) && window(kb, u_b, wb) && combine<T>(wa, wb, p[bias_block], residual);
  }
};

/// Bias random walk between consecutive bias segments: (b_{k+1} - b_k) / sigma.
/// Blocks: bias k, bias k+1.
struct BiasWalkCost {
  static constexpr int kResiduals = 6;
  Eigen::Matrix<double, 6, 1> inv_sigma = Eigen::Matrix<double, 6, 1>::Ones();

  template <class T>
  bool operator()(const T* const* p, T* residual) const {
    for (int i = 0; i < 6; ++i) residual[i] = T(inv_sigma[i]) * (p[1][i] - p[0][i]);
    return true;
  }
};

/// Prior keeping T_a gravity aligned: the anchor's z axis R_a e_z has no
/// horizontal component (odom and map are both gravity aligned); yaw stays free.
/// Blocks: T_a.
struct AnchorTiltCost {
  static constexpr int kResiduals = 2;
  double inv_sigma = 100.0;

  template <class T>
  bool operator()(const T* const* p, T* residual) const {
    const Eigen::Quaternion<T> q(p[0][3], p[0][0], p[0][1], p[0][2]);
    const geometry::Vec3<T> z = q * geometry::Vec3<T>(T(0), T(0), T(1));
    residual[0] = T(inv_sigma) * z.x();
    residual[1] = T(inv_sigma) * z.y();
    return true;
  }
};

/// Weak prior on one knot at a fixed value: [p - p0; Log(q0^-1 q)] / sigma (gaps in the data).
/// Blocks: the knot.
struct KnotPriorCost {
  static constexpr int kResiduals = 6;
  geometry::SE3d prior;
  double inv_sigma = 1.0;

  template <class T>
  bool operator()(const T* const* p, T* residual) const {
    const geometry::SE3<T> x = geometry::SE3<T>::from_array(p[0]);
    const geometry::Vec3<T> dp = x.t - prior.t.cast<T>();
    const geometry::Vec3<T> dq = geometry::so3::log(Eigen::Quaternion<T>(prior.q.cast<T>().conjugate() * x.q));
    for (int i = 0; i < 3; ++i) {
      residual[i] = T(inv_sigma) * dp[i];
      residual[3 + i] = T(inv_sigma) * dq[i];
    }
    return true;
  }
};

/// Smoothness regulariser over knots k-1, k, k+1 (beyond [P]): with one scan
/// per knot spacing, d_o / e_Delta at the scan stamps alone leave about two
/// knots' worth of wiggle unobserved. Second differences, expressed in knot
/// k's frame so the residual is invariant under the gauge T_X <- G T_X:
///   [R_k^T (p_{k+1} - 2 p_k + p_{k-1}) / sigma_p;  (Log(R_k^T R_{k+1}) - Log(R_{k-1}^T R_k)) / sigma_R].
/// Blocks: knots k-1, k, k+1.
struct KnotSmoothnessCost {
  static constexpr int kResiduals = 6;
  double inv_sigma_p = 20.0;
  double inv_sigma_R = 100.0;

  template <class T>
  bool operator()(const T* const* p, T* residual) const {
    const geometry::SE3<T> a = geometry::SE3<T>::from_array(p[0]);
    const geometry::SE3<T> b = geometry::SE3<T>::from_array(p[1]);
    const geometry::SE3<T> c = geometry::SE3<T>::from_array(p[2]);
    const geometry::Vec3<T> dd = b.q.conjugate() * geometry::Vec3<T>(c.t - T(2) * b.t + a.t);
    const geometry::Vec3<T> w1 = geometry::so3::log(Eigen::Quaternion<T>(b.q.conjugate() * c.q));
    const geometry::Vec3<T> w0 = geometry::so3::log(Eigen::Quaternion<T>(a.q.conjugate() * b.q));
    for (int i = 0; i < 3; ++i) {
      residual[i] = T(inv_sigma_p) * dd[i];
      residual[3 + i] = T(inv_sigma_R) * (w1[i] - w0[i]);
    }
    return true;
  }
};

// ---------------------------------------------------------------------------
// Fixed-size AutoDiff from a runtime knot count.
// ---------------------------------------------------------------------------
namespace detail {
/// Adapts a functor taking (T const* const* p, T* r) to Ceres' variadic call.
template <class F, std::size_t NumBlocks>
struct Unpacked {
  F f;
  template <class... A>
  bool operator()(A... a) const {
    static_assert(sizeof...(A) == NumBlocks + 1, "one pointer per block plus the residual");
    return call(std::make_index_sequence<NumBlocks>{}, std::make_tuple(a...));
  }
  template <std::size_t... I, class Tuple>
  bool call(std::index_sequence<I...>, const Tuple& tup) const {
    auto* out = std::get<NumBlocks>(tup);
    using T = std::remove_pointer_t<decltype(out)>;
    const T* params[NumBlocks] = {std::get<I>(tup)...};
    return f(params, out);
  }
};

template <std::size_t>
constexpr int knot_size() {
  return geometry::kKnotSize;
}

template <class F, int... Extra, std::size_t... K>
ceres::CostFunction* make_cost_impl(const F& f, std::index_sequence<K...>) {
  constexpr std::size_t n = sizeof...(K) + sizeof...(Extra);
  using U = Unpacked<F, n>;
  return new ceres::AutoDiffCostFunction<U, F::kResiduals, knot_size<K>()..., Extra...>(new U{f});
}
}  // namespace detail

/// AutoDiff cost of functor f over NumKnots knot blocks followed by blocks of sizes Extra...
template <std::size_t NumKnots, int... Extra, class F>
ceres::CostFunction* make_cost(const F& f) {
  return detail::make_cost_impl<F, Extra...>(f, std::make_index_sequence<NumKnots>{});
}

/// The same for a two-time residual over the runtime knot count of a KnotPair
/// (4..8); nullptr for another count.
template <int... Extra, class F>
ceres::CostFunction* make_pair_cost(const F& f, std::size_t num_knots) {
  switch (num_knots) {
    case 4: return make_cost<4, Extra...>(f);
    case 5: return make_cost<5, Extra...>(f);
    case 6: return make_cost<6, Extra...>(f);
    case 7: return make_cost<7, Extra...>(f);
    case 8: return make_cost<8, Extra...>(f);
    default: return nullptr;
  }
}

}  // namespace georeg::graph
