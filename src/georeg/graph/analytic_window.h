#pragma once
// Analytic Jacobians of one spline window T_X(t) (and v = dp_X/dt) with
// respect to its 4 knots, in the form Ceres consumes: "ambient" Jacobians
// over the knots' [qx qy qz qw x y z] whose product with the knot manifold's
// PlusJacobian is the exact tangent Jacobian ([P] III-E residuals over the
// spline; Sommer et al. CVPR'20 for the rotation part, via
// geometry::CubicBSpline::pose's right-perturbation Jacobians).
//
// Ceres' EigenQuaternionManifold moves a knot by q <- [cos|d|, sin|d| d/|d|] * q
// (left, half angle), i.e. R <- Exp(2 d) R = R Exp(2 R^T d); its PlusJacobian P
// (4x3) at a unit q has orthonormal columns. For a function with right-
// perturbation Jacobian J_phi (R <- R Exp(phi)) we write J_amb = J_phi 2 R^T P^T:
// then J_amb P = J_phi 2 R^T = the tangent Jacobian, exactly. (J_amb differs from
// the true ambient Jacobian only along q itself, which no manifold step moves.)
//
// The window's output quaternion q(t) moves with its right perturbation eps
// as dq = S eps, S = 1/2 [w I + [v]x ; -v^T] (q = [v, w]).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

#include "georeg/geometry/b_spline.h"
#include "georeg/geometry/se3.h"

namespace georeg::graph {

/// d window / d knots for one window (4 knots).
struct WindowJacobian {
  std::array<Eigen::Matrix4d, 4> dq;  ///< d q(t) [xyzw] / d knot quaternion [xyzw] ("ambient", see above)
  std::array<Eigen::Matrix<double, 3, 4>, 4> drot;  ///< d eps(t) / d knot quaternion (right perturbation of R(t))
  std::array<double, 4> wp{};         ///< d p(t) / d p_knot = wp I
  std::array<double, 4> wv{};         ///< d v(t) / d p_knot = wv I (velocity windows)
};

namespace detail {
/// P^T of EigenQuaternionManifold at q (3x4): rows d(q)/d(delta_i).
inline Eigen::Matrix<double, 3, 4> quaternion_plus_jacobian_t(const Eigen::Quaterniond& q) {
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  Eigen::Matrix<double, 4, 3> P;
  P << w, z, -y,  //
      -z, w, x,   //
      y, -x, w,   //
      -x, -y, -z;
  return P.transpose();
}
/// S: d q / d eps for q <- q Exp(eps) (4x3, [xyzw] rows).
inline Eigen::Matrix<double, 4, 3> quaternion_right_jacobian(const Eigen::Quaterniond& q) {
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  Eigen::Matrix<double, 4, 3> S;
  S << w, -z, y,  //
      z, w, -x,   //
      -y, x, w,   //
      -x, -y, -z;
  return 0.5 * S;
}
}  // namespace detail

/// out = [qx qy qz qw x y z] (+ [vx vy vz] when with_velocity) of T_X at u in
/// the window of knots k[0..3] (each [qx qy qz qw x y z]); knot_dt scales v.
inline void window_with_jacobian(const double* const k[4], double u, double knot_dt, bool with_velocity,
                                 double* out, WindowJacobian& J) {
  std::vector<geometry::SE3d> knots;
  knots.reserve(4);
  for (int j = 0; j < 4; ++j) knots.push_back(geometry::SE3d::from_array(k[j]));
  // One segment, t0 = 0, dt = 1: t = u (valid range [0, 1]).
  const geometry::CubicBSpline s(0.0, 1.0, knots);
  geometry::PoseJacobian PJ;
  const geometry::SE3d T = s.pose(u, &PJ);
  T.to_array(out);
  const Eigen::Matrix<double, 4, 3> S = detail::quaternion_right_jacobian(T.q);
  for (int j = 0; j < 4; ++j) {
    const Eigen::Quaterniond qn = Eigen::Quaterniond(k[j][3], k[j][0], k[j][1], k[j][2]).normalized();
    const Eigen::Matrix<double, 3, 4> M =
        2.0 * qn.toRotationMatrix().transpose() * detail::quaternion_plus_jacobian_t(qn);
    J.drot[j] = PJ.rotation.d_rot[j] * M;
    J.dq[j] = S * J.drot[j];
    J.wp[j] = PJ.position.weight[j];
  }
  if (with_velocity) {
    geometry::PositionJacobian VJ;
    const Eigen::Vector3d v = s.linear_velocity_world(u, &VJ) / knot_dt;
    out[7] = v.x();
    out[8] = v.y();
    out[9] = v.z();
    for (int j = 0; j < 4; ++j) J.wv[j] = VJ.weight[j] / knot_dt;
  }
}

}  // namespace georeg::graph
