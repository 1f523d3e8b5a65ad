#pragma once
// SO(3): exp/log, hat/vee, adjoint, Jacobians, geodesic interpolation.
//
// Conventions (shared by se3.h, b_spline.h and every module using them):
// - Rotations are unit quaternions `Eigen::Quaternion<T>`; raw storage uses
//   Eigen's coefficient order [qx qy qz qw]. A quaternion q_AB rotates
//   vectors from frame B into frame A: v_A = q_AB * v_B.
// - Tangent vectors phi in R^3 are rotation vectors (axis * angle [rad]).
//   Exp(phi) = exp(hat(phi)); Log is its inverse with angle in [0, pi].
// - Right Jacobian J_r and left Jacobian J_l (Barfoot / Sola):
//     Exp(phi + d) ~= Exp(phi) Exp(J_r(phi) d)        (right perturbation)
//     Exp(phi + d) ~= Exp(J_l(phi) d) Exp(phi)        (left perturbation)
//     Log(Exp(phi) Exp(e)) ~= phi + J_r^-1(phi) e,   Log(Exp(e) Exp(phi)) ~= phi + J_l^-1(phi) e
//   J_l(phi) = J_r(-phi) = Exp(phi) J_r(phi).
// - georeg perturbs rotations on the RIGHT, R <- R Exp(delta) (delta in the
//   body/child frame), wherever a Jacobian "with respect to a rotation" is
//   given (spline knots, alignment, registration).
// - Adjoint: R Exp(phi) R^T = Exp(Ad(R) phi) with Ad(R) = R.
//
// Every function is templated on the scalar so Ceres Jets work. Near angle 0
// the functions switch to Taylor series in theta^2 (no sqrt of 0, so Jet
// derivatives stay finite and exact); Log is computed from the quaternion
// with atan2, which stays well conditioned near angle pi.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace georeg::geometry {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

namespace so3 {

/// Below this angle [rad] the closed forms are replaced by Taylor series.
/// Series are truncated after the theta^4 term: error ~ theta^6 ~ 1e-24.
inline constexpr double kSmallAngle = 1e-4;

/// hat(w) v = w x v.
template <class T>
Mat3<T> hat(const Vec3<T>& w) {
  Mat3<T> m;
  m << T(0), -w.z(), w.y(),  //
      w.z(), T(0), -w.x(),   //
      -w.y(), w.x(), T(0);
  return m;
}

/// Inverse of hat for a skew-symmetric matrix (uses the antisymmetric part).
template <class T>
Vec3<T> vee(const Mat3<T>& m) {
  return Vec3<T>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * T(0.5);
}

/// Exp: rotation vector -> unit quaternion.
template <class T>
Eigen::Quaternion<T> exp(const Vec3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = phi.squaredNorm();
  T real, imag_factor;  // q = [imag_factor * phi, real]
  if (theta2 < T(kSmallAngle * kSmallAngle)) {
    // cos(theta/2), sin(theta/2)/theta
    real = T(1) - theta2 / T(8) + theta2 * theta2 / T(384);
    imag_factor = T(0.5) - theta2 / T(48) + theta2 * theta2 / T(3840);
  } else {
    const T theta = sqrt(theta2);
    real = cos(theta / T(2));
    imag_factor = sin(theta / T(2)) / theta;
  }
  return Eigen::Quaternion<T>(real, imag_factor * phi.x(), imag_factor * phi.y(),
                              imag_factor * phi.z());
}

/// Log: unit quaternion -> rotation vector with angle in [0, pi]. q and -q
/// give the same result (except at exactly pi, where both +-pi axes are valid).
template <class T>
Vec3<T> log(const Eigen::Quaternion<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  // Shortest rotation: w >= 0.
  const Eigen::Quaternion<T> q = q_in.w() < T(0) ? Eigen::Quaternion<T>(-q_in.coeffs()) : q_in;
  const Vec3<T> v = q.vec();
  const T n2 = v.squaredNorm();
  const T w = q.w();
  T factor;  // phi = factor * v, factor = theta / |v| = 2 atan2(|v|, w) / |v|
  if (n2 < T(kSmallAngle * kSmallAngle)) {
    // 2 atan(x)/x with x = |v|/w: 2/w (1 - n2/(3 w^2) + n2^2/(5 w^4))
    const T w2 = w * w;
    factor = T(2) / w * (T(1) - n2 / (T(3) * w2) + n2 * n2 / (T(5) * w2 * w2));
  } else {
    const T n = sqrt(n2);
    factor = T(2) * atan2(n, w) / n;
  }
  return factor * v;
}

/// Log of a rotation matrix (via Eigen's robust matrix -> quaternion conversion).
template <class T>
Vec3<T> log(const Mat3<T>& R) {
  return log(Eigen::Quaternion<T>(R));
}

/// Adjoint of SO(3): R Exp(phi) R^T = Exp(R phi).
template <class T>
Mat3<T> adjoint(const Eigen::Quaternion<T>& q) {
  return q.toRotationMatrix();
}

namespace detail {
/// c1 = (1 - cos theta)/theta^2, c2 = (theta - sin theta)/theta^3.
template <class T>
void jacobian_coefficients(const T& theta2, T& c1, T& c2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (theta2 < T(kSmallAngle * kSmallAngle)) {
    c1 = T(0.5) - theta2 / T(24) + theta2 * theta2 / T(720);
    c2 = T(1) / T(6) - theta2 / T(120) + theta2 * theta2 / T(5040);
  } else {
    const T theta = sqrt(theta2);
    const T s_half = sin(theta / T(2));
    c1 = T(2) * s_half * s_half / theta2;  // 1 - cos = 2 sin^2(theta/2): no cancellation
    c2 = (theta - sin(theta)) / (theta2 * theta);
  }
}
/// c = 1/theta^2 - (1 + cos theta)/(2 theta sin theta), written with half
/// angles, cos(theta/2) / (2 theta sin(theta/2)), so it stays finite near pi.
template <class T>
T inverse_jacobian_coefficient(const T& theta2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (theta2 < T(kSmallAngle * kSmallAngle)) {
    return T(1) / T(12) + theta2 / T(720) + theta2 * theta2 / T(30240);
  }
  const T theta = sqrt(theta2);
  return T(1) / theta2 - cos(theta / T(2)) / (T(2) * theta * sin(theta / T(2)));
}
}  // namespace detail

/// Right Jacobian: J_r(phi) = I - (1-cos)/th^2 hat(phi) + (th - sin)/th^3 hat(phi)^2.
template <class T>
Mat3<T> right_jacobian(const Vec3<T>& phi) {
  T c1, c2;
  detail::jacobian_coefficients(phi.squaredNorm(), c1, c2);
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() - c1 * W + c2 * W * W;
}

/// Left Jacobian: J_l(phi) = J_r(-phi).
template <class T>
Mat3<T> left_jacobian(const Vec3<T>& phi) {
  T c1, c2;
  detail::jacobian_coefficients(phi.squaredNorm(), c1, c2);
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() + c1 * W + c2 * W * W;
}

/// J_r^-1(phi) = I + 1/2 hat(phi) + (1/th^2 - (1+cos)/(2 th sin)) hat(phi)^2
/// (singular only at |phi| = 2 pi, outside Log's range).
template <class T>
Mat3<T> right_jacobian_inv(const Vec3<T>& phi) {
  const T c = detail::inverse_jacobian_coefficient(phi.squaredNorm());
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() + T(0.5) * W + c * W * W;
}

/// J_l^-1(phi) = J_r^-1(-phi).
template <class T>
Mat3<T> left_jacobian_inv(const Vec3<T>& phi) {
  const T c = detail::inverse_jacobian_coefficient(phi.squaredNorm());
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() - T(0.5) * W + c * W * W;
}

/// Geodesic interpolation q0 Exp(s Log(q0^-1 q1)); s = 0 gives q0, s = 1 gives q1.
template <class T>
Eigen::Quaternion<T> interpolate(const Eigen::Quaternion<T>& q0, const Eigen::Quaternion<T>& q1,
                                 const T& s) {
  return q0 * exp(Vec3<T>(s * log(Eigen::Quaternion<T>(q0.conjugate() * q1))));
}

}  // namespace so3
}  // namespace georeg::geometry
