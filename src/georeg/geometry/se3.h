#pragma once
// SE(3): rigid transforms as unit quaternion + translation, exp/log,
// hat/vee, adjoint, left/right Jacobians and interpolation.
//
// Conventions (see also so3.h):
// - SE3<T> T_AB = (q_AB, t_AB) maps points from frame B into frame A:
//   p_A = T_AB * p_B = q_AB * p_B + t_AB. Composition T_AC = T_AB * T_BC.
// - Tangent vectors are xi = [rho; phi] in R^6: TRANSLATION FIRST, then
//   rotation (Barfoot / Sophus ordering). Exp(xi) = (Exp_SO3(phi), J_l(phi) rho),
//   i.e. the matrix exponential of hat(xi) = [hat(phi) rho; 0 0].
// - Jacobians follow so3.h, with 6x6 blocks in the [rho; phi] ordering:
//     Exp(xi + d) ~= Exp(xi) Exp(J_r(xi) d)   (right),  ~= Exp(J_l(xi) d) Exp(xi)  (left)
//   J_l(xi) = [[J_l(phi), Q(rho, phi)], [0, J_l(phi)]] (Barfoot eq. 7.86), J_r(xi) = J_l(-xi).
// - Adjoint: T Exp(xi) T^-1 = Exp(Ad(T) xi), Ad(T) = [[R, hat(t) R], [0, R]].
// - Like SO(3), georeg perturbs poses on the RIGHT: T <- T Exp(delta).
//   (The spline uses the split SO(3) x R^3 perturbation instead; see b_spline.h.)
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "georeg/geometry/so3.h"

namespace georeg::geometry {

template <class T>
using Vec6 = Eigen::Matrix<T, 6, 1>;
template <class T>
using Mat6 = Eigen::Matrix<T, 6, 6>;
template <class T>
using Mat4 = Eigen::Matrix<T, 4, 4>;

/// Rigid transform (q, t). q must be a unit quaternion (see normalized()).
template <class T>
struct SE3 {
  Eigen::Quaternion<T> q = Eigen::Quaternion<T>::Identity();
  Vec3<T> t = Vec3<T>::Zero();

  SE3() = default;
  SE3(const Eigen::Quaternion<T>& q_in, const Vec3<T>& t_in) : q(q_in), t(t_in) {}
  SE3(const Mat3<T>& R, const Vec3<T>& t_in) : q(R), t(t_in) {}

  static SE3 Identity() { return SE3(); }

  /// From raw storage [qx qy qz qw x y z] (the spline knot layout).
  static SE3 from_array(const T* data) {
    return SE3(Eigen::Quaternion<T>(data[3], data[0], data[1], data[2]),
               Vec3<T>(data[4], data[5], data[6]));
  }
  /// To raw storage [qx qy qz qw x y z].
  void to_array(T* data) const {
    data[0] = q.x(); data[1] = q.y(); data[2] = q.z(); data[3] = q.w();
    data[4] = t.x(); data[5] = t.y(); data[6] = t.z();
  }

  SE3 operator*(const SE3& o) const { return SE3(q * o.q, q * o.t + t); }
  Vec3<T> operator*(const Vec3<T>& p) const { return q * p + t; }
  SE3 inverse() const {
    const Eigen::Quaternion<T> qi = q.conjugate();
    return SE3(qi, -(qi * t));
  }
  SE3 normalized() const { return SE3(q.normalized(), t); }

  Mat3<T> rotation_matrix() const { return q.toRotationMatrix(); }
  Mat4<T> matrix() const {
    Mat4<T> m = Mat4<T>::Identity();
    m.template topLeftCorner<3, 3>() = rotation_matrix();
    m.template topRightCorner<3, 1>() = t;
    return m;
  }
  /// Ad(T) = [[R, hat(t) R], [0, R]] for [rho; phi].
  Mat6<T> adjoint() const {
    const Mat3<T> R = rotation_matrix();
    Mat6<T> A = Mat6<T>::Zero();
    A.template topLeftCorner<3, 3>() = R;
    A.template topRightCorner<3, 3>() = so3::hat(t) * R;
    A.template bottomRightCorner<3, 3>() = R;
    return A;
  }

  static SE3 exp(const Vec6<T>& xi);
  Vec6<T> log() const;

  template <class U>
  SE3<U> cast() const {
    return SE3<U>(q.template cast<U>(), t.template cast<U>());
  }
};

using SE3d = SE3<double>;

namespace se3 {

/// hat(xi) = [[hat(phi), rho], [0, 0]] for xi = [rho; phi].
template <class T>
Mat4<T> hat(const Vec6<T>& xi) {
  Mat4<T> m = Mat4<T>::Zero();
  m.template topLeftCorner<3, 3>() = so3::hat(Vec3<T>(xi.template tail<3>()));
  m.template topRightCorner<3, 1>() = xi.template head<3>();
  return m;
}

/// Inverse of hat.
template <class T>
Vec6<T> vee(const Mat4<T>& m) {
  Vec6<T> xi;
  xi.template head<3>() = m.template topRightCorner<3, 1>();
  xi.template tail<3>() = so3::vee(Mat3<T>(m.template topLeftCorner<3, 3>()));
  return xi;
}

/// Exp([rho; phi]) = (Exp(phi), J_l(phi) rho).
template <class T>
SE3<T> exp(const Vec6<T>& xi) {
  const Vec3<T> rho = xi.template head<3>();
  const Vec3<T> phi = xi.template tail<3>();
  return SE3<T>(so3::exp(phi), so3::left_jacobian(phi) * rho);
}

/// Log(T) = [J_l^-1(phi) t; phi] with phi = Log(q) (angle in [0, pi]).
template <class T>
Vec6<T> log(const SE3<T>& X) {
  const Vec3<T> phi = so3::log(X.q);
  Vec6<T> xi;
  xi.template head<3>() = so3::left_jacobian_inv(phi) * X.t;
  xi.template tail<3>() = phi;
  return xi;
}

template <class T>
Mat6<T> adjoint(const SE3<T>& X) {
  return X.adjoint();
}

/// Below this rotation angle [rad] Q(rho, phi) uses its Taylor series.
inline constexpr double kQSeriesAngle = 0.3;

/// Barfoot's Q(rho, phi), the upper right block of the SE(3) left Jacobian.
template <class T>
Mat3<T> left_jacobian_q(const Vec3<T>& rho, const Vec3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = phi.squaredNorm();
  T a, b, c;
  if (theta2 < T(kQSeriesAngle * kQSeriesAngle)) {
    // The closed forms cancel like eps / theta^4; series to theta^8/theta^10 (next terms < 1e-16 at 0.3).
    const T x = theta2;
    a = T(1) / T(6) - x / T(120) + x * x / T(5040) - x * x * x / T(362880) + x * x * x * x / T(39916800) -
        x * x * x * x * x / T(6227020800.0);
    b = T(1) / T(24) - x / T(720) + x * x / T(40320) - x * x * x / T(3628800) +
        x * x * x * x / T(479001600);
    c = T(1) / T(120) - x / T(2520) + x * x / T(120960) - x * x * x / T(9979200) +
        x * x * x * x / T(1245404160);
  } else {
    const T theta = sqrt(theta2);
    const T s = sin(theta), co = cos(theta);
    a = (theta - s) / (theta2 * theta);                                    // (th - sin)/th^3
    b = (theta2 + T(2) * co - T(2)) / (T(2) * theta2 * theta2);            // (th^2 + 2cos - 2)/(2 th^4)
    c = (T(2) * theta - T(3) * s + theta * co) / (T(2) * theta2 * theta2 * theta);  // /(2 th^5)
  }
  const Mat3<T> P = so3::hat(phi), Rh = so3::hat(rho);
  const Mat3<T> PR = P * Rh, RP = Rh * P, PRP = P * Rh * P;
  return T(0.5) * Rh + a * (PR + RP + PRP) + b * (P * PR + RP * P - T(3) * PRP) +
         c * (PRP * P + P * PRP);
}

/// Left Jacobian of SE(3) in [rho; phi] ordering.
template <class T>
Mat6<T> left_jacobian(const Vec6<T>& xi) {
  const Vec3<T> rho = xi.template head<3>();
  const Vec3<T> phi = xi.template tail<3>();
  const Mat3<T> J = so3::left_jacobian(phi);
  Mat6<T> out = Mat6<T>::Zero();
  out.template topLeftCorner<3, 3>() = J;
  out.template bottomRightCorner<3, 3>() = J;
  out.template topRightCorner<3, 3>() = left_jacobian_q(rho, phi);
  return out;
}

/// Right Jacobian J_r(xi) = J_l(-xi).
template <class T>
Mat6<T> right_jacobian(const Vec6<T>& xi) {
  return left_jacobian(Vec6<T>(-xi));
}

/// J_l^-1(xi) = [[J_l^-1, -J_l^-1 Q J_l^-1], [0, J_l^-1]].
template <class T>
Mat6<T> left_jacobian_inv(const Vec6<T>& xi) {
  const Vec3<T> rho = xi.template head<3>();
  const Vec3<T> phi = xi.template tail<3>();
  const Mat3<T> Ji = so3::left_jacobian_inv(phi);
  Mat6<T> out = Mat6<T>::Zero();
  out.template topLeftCorner<3, 3>() = Ji;
  out.template bottomRightCorner<3, 3>() = Ji;
  out.template topRightCorner<3, 3>() = -Ji * left_jacobian_q(rho, phi) * Ji;
  return out;
}

/// J_r^-1(xi) = J_l^-1(-xi).
template <class T>
Mat6<T> right_jacobian_inv(const Vec6<T>& xi) {
  return left_jacobian_inv(Vec6<T>(-xi));
}

/// Geodesic interpolation T0 Exp(s Log(T0^-1 T1)).
template <class T>
SE3<T> interpolate(const SE3<T>& T0, const SE3<T>& T1, const T& s) {
  return T0 * exp(Vec6<T>(s * log(T0.inverse() * T1)));
}

}  // namespace se3

template <class T>
SE3<T> SE3<T>::exp(const Vec6<T>& xi) {
  return se3::exp(xi);
}
template <class T>
Vec6<T> SE3<T>::log() const {
  return se3::log(*this);
}

}  // namespace georeg::geometry
