#include "georeg/geometry/so3.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <vector>

#include "geometry/test_util.h"

namespace georeg::geometry {
namespace {

using test::numeric_jacobian;
using Q = Eigen::Quaterniond;
using V = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

/// Angles from exactly 0 over the Taylor threshold up to pi.
std::vector<double> so3_test_angles() {
  return {0.0, 1e-12, 1e-9, 1e-6, 0.5 * so3::kSmallAngle, 2.0 * so3::kSmallAngle, 1e-3, 0.1, 1.0,
          2.0, 3.0, M_PI - 1e-3, M_PI - 1e-6};
}

/// Reference rotation matrix by Rodrigues' formula (independent of so3.h).
M3 rodrigues(const V& phi) {
  const double th = phi.norm();
  if (th == 0.0) return M3::Identity();
  return Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
}

TEST(So3, HatVee) {
  const V w = test::random_vector(2.0), v = test::random_vector(2.0);
  EXPECT_LT((so3::hat(w) * v - w.cross(v)).norm(), 1e-14);
  EXPECT_LT((so3::vee(so3::hat(w)) - w).norm(), 1e-15);
  EXPECT_LT((so3::hat(w) + so3::hat(w).transpose()).norm(), 1e-15);
}

TEST(So3, ExpMatchesRodriguesAndLogInverts) {
  for (double angle : so3_test_angles()) {
    for (int rep = 0; rep < 5; ++rep) {
      const V phi = test::random_rotvec(angle);
      const Q q = so3::exp(phi);
      EXPECT_NEAR(q.norm(), 1.0, 1e-15) << angle;
      EXPECT_LT((q.toRotationMatrix() - rodrigues(phi)).norm(), 1e-14) << angle;
      const V back = so3::log(q);
      EXPECT_LT((back - phi).norm(), 1e-13 * std::max(1.0, angle) + 1e-15) << "angle " << angle;
      // -q is the same rotation.
      EXPECT_LT((so3::log(Q(-q.coeffs())) - phi).norm(), 1e-13) << angle;
    }
  }
}

TEST(So3, LogNearPi) {
  for (double eps : {1e-3, 1e-6, 1e-9, 0.0}) {
    const V axis = test::random_unit();
    const double theta = M_PI - eps;
    const Q q(Eigen::AngleAxisd(theta, axis));
    const V phi = so3::log(q);
    EXPECT_NEAR(phi.norm(), theta, 1e-12) << eps;
    // The axis is defined up to sign at exactly pi.
    EXPECT_NEAR(std::abs(phi.normalized().dot(axis)), 1.0, 1e-12) << eps;
    if (eps > 0.0) {
      EXPECT_GT(phi.normalized().dot(axis), 0.0) << eps;
    }
    // Slightly past pi the shortest rotation is 2 pi - theta about -axis.
    const Q q_past(Eigen::AngleAxisd(M_PI + eps, axis));
    const V phi_past = so3::log(q_past);
    EXPECT_NEAR(phi_past.norm(), M_PI - eps, 1e-12);
    EXPECT_LT((so3::exp(phi_past).toRotationMatrix() - q_past.toRotationMatrix()).norm(), 1e-12);
  }
  // From a rotation matrix (goes through Eigen's matrix -> quaternion).
  const V axis = test::random_unit();
  const M3 R = Eigen::AngleAxisd(M_PI - 1e-7, axis).toRotationMatrix();
  EXPECT_LT((so3::exp(so3::log(R)).toRotationMatrix() - R).norm(), 1e-12);
}

TEST(So3, AdjointConjugatesExp) {
  const Q R = test::random_quat();
  const V phi = test::random_rotvec(0.7);
  const M3 lhs = (R * so3::exp(phi) * R.conjugate()).toRotationMatrix();
  const M3 rhs = so3::exp(V(so3::adjoint(R) * phi)).toRotationMatrix();
  EXPECT_LT((lhs - rhs).norm(), 1e-14);
}

TEST(So3, JacobiansMatchFiniteDifferences) {
  for (double angle : so3_test_angles()) {
    for (int rep = 0; rep < 3; ++rep) {
      const V phi = test::random_rotvec(angle);
      const Q E = so3::exp(phi);
      // J_r: Exp(phi + d) = Exp(phi) Exp(J_r d).
      const M3 Jr_num = numeric_jacobian<3, 3>([&](const V& d) {
        return V(so3::log(Q(E.conjugate() * so3::exp(V(phi + d)))));
      });
      const M3 Jl_num = numeric_jacobian<3, 3>([&](const V& d) {
        return V(so3::log(Q(so3::exp(V(phi + d)) * E.conjugate())));
      });
      // J_r^-1: Log(Exp(phi) Exp(e)) = phi + J_r^-1 e.
      const M3 Jri_num = numeric_jacobian<3, 3>([&](const V& e) { return V(so3::log(Q(E * so3::exp(e)))); });
      const M3 Jli_num = numeric_jacobian<3, 3>([&](const V& e) { return V(so3::log(Q(so3::exp(e) * E))); });
      const double tol = 1e-7;
      EXPECT_LT((so3::right_jacobian(phi) - Jr_num).norm(), tol) << "angle " << angle;
      EXPECT_LT((so3::left_jacobian(phi) - Jl_num).norm(), tol) << "angle " << angle;
      // Within h of pi the finite difference of Log wraps around; there only the identities below apply.
      if (angle < M_PI - 1e-4) {
        EXPECT_LT((so3::right_jacobian_inv(phi) - Jri_num).norm(), tol) << "angle " << angle;
        EXPECT_LT((so3::left_jacobian_inv(phi) - Jli_num).norm(), tol) << "angle " << angle;
      }
      // Closed-form identities.
      EXPECT_LT((so3::right_jacobian(phi) * so3::right_jacobian_inv(phi) - M3::Identity()).norm(), 1e-10);
      EXPECT_LT((so3::left_jacobian(phi) * so3::left_jacobian_inv(phi) - M3::Identity()).norm(), 1e-10);
      EXPECT_LT((so3::left_jacobian(phi) - E.toRotationMatrix() * so3::right_jacobian(phi)).norm(), 1e-13);
    }
  }
}

TEST(So3, InverseJacobianStaysFiniteNearPi) {
  const V phi = test::random_rotvec(M_PI - 1e-9);
  const M3 Ji = so3::right_jacobian_inv(phi);
  EXPECT_TRUE(Ji.allFinite());
  EXPECT_LT((so3::right_jacobian(phi) * Ji - M3::Identity()).norm(), 1e-8);
}

TEST(So3, InterpolateIsGeodesic) {
  const Q q0 = test::random_quat();
  const V phi = test::random_rotvec(2.5);
  const Q q1 = q0 * so3::exp(phi);
  EXPECT_LT((so3::interpolate(q0, q1, 0.0).toRotationMatrix() - q0.toRotationMatrix()).norm(), 1e-14);
  EXPECT_LT((so3::interpolate(q0, q1, 1.0).toRotationMatrix() - q1.toRotationMatrix()).norm(), 1e-13);
  for (double s : {0.25, 0.5, 0.8}) {
    const Q qs = so3::interpolate(q0, q1, s);
    // Constant speed along the geodesic: angles from q0 and to q1 split s : 1-s.
    EXPECT_NEAR(so3::log(Q(q0.conjugate() * qs)).norm(), s * phi.norm(), 1e-12);
    EXPECT_NEAR(so3::log(Q(qs.conjugate() * q1)).norm(), (1 - s) * phi.norm(), 1e-12);
  }
  // Takes the short way even when q1 is stored with w < 0.
  const Q q1_neg(-q1.coeffs());
  EXPECT_LT((so3::interpolate(q0, q1_neg, 0.5).toRotationMatrix() -
             so3::interpolate(q0, q1, 0.5).toRotationMatrix()).norm(), 1e-13);
}

// Jets: derivatives through exp/log equal finite differences, also at angle 0.
TEST(So3, JetDerivativesOfExpAndLog) {
  using J = ceres::Jet<double, 3>;
  for (double angle : {0.0, 1e-8, 1e-5, 0.4, 3.0}) {
    const V phi = test::random_rotvec(angle);
    const Vec3<J> phi_j(J(phi.x(), 0), J(phi.y(), 1), J(phi.z(), 2));
    const Eigen::Quaternion<J> qj = so3::exp(phi_j);
    // d(q.vec)/d phi numerically.
    const M3 dq_num = numeric_jacobian<3, 3>([&](const V& d) { return V(so3::exp(V(phi + d)).vec()); });
    M3 dq_jet;
    for (int r = 0; r < 3; ++r) dq_jet.row(r) = qj.vec()[r].v.transpose();
    EXPECT_LT((dq_jet - dq_num).norm(), 1e-8) << angle;
    // log(exp(phi)) = phi: the Jet derivative must be the identity.
    const Vec3<J> back = so3::log(qj);
    M3 dback;
    for (int r = 0; r < 3; ++r) dback.row(r) = back[r].v.transpose();
    EXPECT_LT((dback - M3::Identity()).norm(), 1e-8) << angle;
    // Jet values equal the double values.
    EXPECT_LT((V(back[0].a, back[1].a, back[2].a) - phi).norm(), 1e-13);
  }
}

TEST(So3, JetJacobiansEqualDouble) {
  using J = ceres::Jet<double, 3>;
  const V phi = test::random_rotvec(1.3);
  const Vec3<J> phi_j = phi.cast<J>();
  const Mat3<J> Jr = so3::right_jacobian_inv(phi_j);
  const M3 ref = so3::right_jacobian_inv(phi);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(Jr(r, c).a, ref(r, c), 1e-15);
}

}  // namespace
}  // namespace georeg::geometry
