#include "georeg/geometry/se3.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "geometry/test_util.h"

namespace georeg::geometry {
namespace {

using test::numeric_jacobian;
using V3 = Eigen::Vector3d;
using V6 = Eigen::Matrix<double, 6, 1>;
using M6 = Eigen::Matrix<double, 6, 6>;
using M4 = Eigen::Matrix4d;

V6 random_twist(double angle, double trans) {
  V6 xi;
  xi << test::random_vector(trans), test::random_rotvec(angle);
  return xi;
}

SE3d random_pose() { return SE3d(test::random_quat(), test::random_vector(10.0)); }

/// Matrix exponential by scaling and squaring of a Taylor series (independent reference).
M4 expm(const M4& A) {
  int squarings = 0;
  double norm = A.norm();
  while (norm > 0.1) {
    norm *= 0.5;
    ++squarings;
  }
  const M4 B = A / std::pow(2.0, squarings);
  M4 E = M4::Identity(), term = M4::Identity();
  for (int k = 1; k < 20; ++k) {
    term = term * B / k;
    E += term;
  }
  for (int i = 0; i < squarings; ++i) E = E * E;
  return E;
}

std::vector<double> se3_test_angles() { return {0.0, 1e-9, 1e-5, 0.05, 0.299, 0.301, 0.5, 2.0, M_PI - 1e-3}; }

TEST(Se3, TangentOrderingIsTranslationFirst) {
  V6 xi = V6::Zero();
  xi.head<3>() = V3(1.0, -2.0, 3.0);
  const SE3d T = SE3d::exp(xi);
  EXPECT_LT((T.t - V3(1.0, -2.0, 3.0)).norm(), 1e-15);
  EXPECT_NEAR(T.q.w(), 1.0, 1e-15);
  xi.setZero();
  xi.tail<3>() = V3(0.0, 0.0, 0.5);
  const SE3d R = SE3d::exp(xi);
  EXPECT_LT(R.t.norm(), 1e-15);
  EXPECT_NEAR(std::atan2(R.rotation_matrix()(1, 0), R.rotation_matrix()(0, 0)), 0.5, 1e-15);
}

TEST(Se3, ExpMatchesMatrixExponentialAndLogInverts) {
  for (double angle : se3_test_angles()) {
    for (int rep = 0; rep < 4; ++rep) {
      const V6 xi = random_twist(angle, 5.0);
      const SE3d T = se3::exp(xi);
      EXPECT_LT((T.matrix() - expm(se3::hat(xi))).norm(), 1e-12) << angle;
      EXPECT_LT((T.log() - xi).norm(), 1e-11) << angle;
      EXPECT_LT((se3::vee(se3::hat(xi)) - xi).norm(), 1e-15);
    }
  }
}

TEST(Se3, GroupOperations) {
  const SE3d A = random_pose(), B = random_pose();
  const V3 p = test::random_vector(4.0);
  EXPECT_LT(((A * B).matrix() - A.matrix() * B.matrix()).norm(), 1e-12);
  EXPECT_LT((A.inverse().matrix() - A.matrix().inverse()).norm(), 1e-12);
  EXPECT_LT((A * p - (A.matrix() * p.homogeneous()).head<3>()).norm(), 1e-12);
  EXPECT_LT((A.inverse() * (A * p) - p).norm(), 1e-12);
  double raw[7];
  A.to_array(raw);
  EXPECT_EQ(raw[3], A.q.w());  // [qx qy qz qw x y z]
  EXPECT_EQ(raw[4], A.t.x());
  const SE3d C = SE3d::from_array(raw);
  EXPECT_LT((C.matrix() - A.matrix()).norm(), 1e-15);
}

TEST(Se3, AdjointConjugatesExp) {
  const SE3d T = random_pose();
  const V6 xi = random_twist(0.8, 3.0);
  const M4 lhs = (T * se3::exp(xi) * T.inverse()).matrix();
  const M4 rhs = se3::exp(V6(T.adjoint() * xi)).matrix();
  EXPECT_LT((lhs - rhs).norm(), 1e-12);
}

TEST(Se3, JacobiansMatchFiniteDifferences) {
  for (double angle : se3_test_angles()) {
    for (int rep = 0; rep < 3; ++rep) {
      const V6 xi = random_twist(angle, 3.0);
      const SE3d E = se3::exp(xi), Ei = E.inverse();
      const M6 Jr_num = numeric_jacobian<6, 6>([&](const V6& d) { return V6((Ei * se3::exp(V6(xi + d))).log()); });
      const M6 Jl_num = numeric_jacobian<6, 6>([&](const V6& d) { return V6((se3::exp(V6(xi + d)) * Ei).log()); });
      const double tol = 2e-7;
      EXPECT_LT((se3::right_jacobian(xi) - Jr_num).norm(), tol) << angle;
      EXPECT_LT((se3::left_jacobian(xi) - Jl_num).norm(), tol) << angle;
      if (angle < M_PI - 1e-4) {  // FD of Log would wrap at pi
        const M6 Jri_num = numeric_jacobian<6, 6>([&](const V6& e) { return V6((E * se3::exp(e)).log()); });
        const M6 Jli_num = numeric_jacobian<6, 6>([&](const V6& e) { return V6((se3::exp(e) * E).log()); });
        EXPECT_LT((se3::right_jacobian_inv(xi) - Jri_num).norm(), tol) << angle;
        EXPECT_LT((se3::left_jacobian_inv(xi) - Jli_num).norm(), tol) << angle;
      }
      EXPECT_LT((se3::right_jacobian(xi) * se3::right_jacobian_inv(xi) - M6::Identity()).norm(), 1e-10);
      EXPECT_LT((se3::left_jacobian(xi) - E.adjoint() * se3::right_jacobian(xi)).norm(), 1e-11) << angle;
    }
  }
}

TEST(Se3, SeriesAndClosedFormAgreeAtTheSwitch) {
  // Q(rho, phi) switches from its series to the closed form at kQSeriesAngle.
  const V3 axis = test::random_unit(), rho = test::random_vector(5.0);
  const Mat3<double> below = se3::left_jacobian_q(rho, V3((se3::kQSeriesAngle * (1 - 1e-12)) * axis));
  const Mat3<double> above = se3::left_jacobian_q(rho, V3((se3::kQSeriesAngle * (1 + 1e-12)) * axis));
  EXPECT_LT((below - above).norm(), 1e-12 * below.norm());
}

TEST(Se3, InterpolateIsGeodesic) {
  const SE3d A = random_pose();
  const V6 xi = random_twist(1.5, 4.0);
  const SE3d B = A * se3::exp(xi);
  EXPECT_LT((se3::interpolate(A, B, 0.0).matrix() - A.matrix()).norm(), 1e-13);
  EXPECT_LT((se3::interpolate(A, B, 1.0).matrix() - B.matrix()).norm(), 1e-12);
  const SE3d M = se3::interpolate(A, B, 0.3);
  EXPECT_LT(((A.inverse() * M).log() - 0.3 * xi).norm(), 1e-12);
}

TEST(Se3, JetLogEqualsDoubleAndDifferentiates) {
  using J = ceres::Jet<double, 6>;
  const V6 xi = random_twist(0.9, 2.0);
  Vec6<J> xj;
  for (int i = 0; i < 6; ++i) xj[i] = J(xi[i], i);
  const Vec6<J> back = se3::exp(xj).log();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(back[i].a, xi[i], 1e-12);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(back[i].v[k], i == k ? 1.0 : 0.0, 1e-10);
  }
}

}  // namespace
}  // namespace georeg::geometry
