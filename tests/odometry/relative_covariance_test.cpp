#include "georeg/odometry/relative_covariance.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>

namespace georeg::odometry {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(RelativeCovariance, ScaledInverseWithFloors) {
  surfel::Matrix6d H = surfel::Matrix6d::Zero();
  H.diagonal() << 1e4, 4e4, 1e5, 1e6, 2e6, 4e6;
  CovarianceConfig c;
  c.scale = 50.0;
  const surfel::Matrix6d S = relative_pose_covariance(H, c);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(S(i, i), c.scale / H(i, i) + std::pow(c.min_sigma_translation_m, 2), 1e-15);
  for (int i = 3; i < 6; ++i)
    EXPECT_NEAR(S(i, i), c.scale / H(i, i) + std::pow(c.min_sigma_rotation_deg * kDeg, 2), 1e-15);
  EXPECT_NEAR((S - S.transpose()).norm(), 0.0, 1e-18);
}

TEST(RelativeCovariance, UnobservedDirectionsGetLargeSigma) {
  // A single ground plane constrains z, roll and pitch only.
  surfel::Matrix6d H = surfel::Matrix6d::Zero();
  H(2, 2) = 1e5;
  H(3, 3) = 1e6;
  H(4, 4) = 1e6;
  CovarianceConfig c;
  const surfel::Matrix6d S = relative_pose_covariance(H, c);
  EXPECT_NEAR(std::sqrt(S(0, 0)), std::hypot(c.unobserved_sigma_translation_m, c.min_sigma_translation_m), 1e-9);
  EXPECT_NEAR(std::sqrt(S(1, 1)), std::hypot(c.unobserved_sigma_translation_m, c.min_sigma_translation_m), 1e-9);
  EXPECT_NEAR(std::sqrt(S(5, 5)),
              std::hypot(c.unobserved_sigma_rotation_deg, c.min_sigma_rotation_deg) * kDeg, 1e-9);
  EXPECT_LT(std::sqrt(S(2, 2)), 0.1);
  // Nothing observed at all: every axis unobserved.
  const surfel::Matrix6d Z = relative_pose_covariance(surfel::Matrix6d::Zero(), c);
  EXPECT_GT(std::sqrt(Z(0, 0)), 0.99 * c.unobserved_sigma_translation_m);
  EXPECT_GT(std::sqrt(Z(3, 3)), 0.99 * c.unobserved_sigma_rotation_deg * kDeg);
  // Positive definite in every case (the pose graph inverts it).
  Eigen::SelfAdjointEigenSolver<surfel::Matrix6d> es(S);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
}

}  // namespace
}  // namespace georeg::odometry
