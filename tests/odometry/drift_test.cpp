#include "georeg/odometry/drift.h"

#include <gtest/gtest.h>

#include <cmath>

#include "georeg/common/error.h"

namespace georeg::odometry {
namespace {

// A straight 200 m line at 1 m spacing in a world-CRS-like frame.
sensors::Trajectory line(double scale = 1.0, Eigen::Vector3d origin = Eigen::Vector3d(356000.0, 5655000.0, 60.0)) {
  sensors::Trajectory t;
  for (int i = 0; i <= 200; ++i) {
    sensors::StampedPose p;
    p.t = 100.0 + 0.1 * i;
    p.p = origin + Eigen::Vector3d(scale * i, 0.0, 0.0);
    t.push_back(p);
  }
  return t;
}

TEST(Drift, RigidlyMovedCopyHasNoDrift) {
  const sensors::Trajectory truth = line();
  sensors::Trajectory est;
  const Eigen::Quaterniond R(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
  for (const auto& p : truth) {
    sensors::StampedPose e = p;
    e.p = R * (p.p - truth.front().p) + Eigen::Vector3d(3.0, -4.0, 1.0);
    e.q = R * p.q;
    est.push_back(e);
  }
  const DriftResult r = evaluate_drift(est, truth);
  EXPECT_EQ(r.matched, 201u);
  EXPECT_NEAR(r.path_length_m, 200.0, 1e-6);
  EXPECT_LT(r.ate_rmse_m, 1e-6);
  EXPECT_LT(r.rpe_translation_pct, 1e-6);
  EXPECT_LT(r.rpe_rotation_deg_per_m, 1e-6);
  EXPECT_EQ(r.per_length.size(), 10u);
  EXPECT_EQ(r.per_length[0].count, 191u);   // starts 0..190 reach 10 m
  EXPECT_EQ(r.per_length[9].count, 101u);   // 100 m segments
}

TEST(Drift, CurvedFlightWithAYawDrift) {
  // A 2 x 100 m "L": on the second leg the estimate has turned by 1 deg about z.
  sensors::Trajectory truth, est;
  for (int i = 0; i <= 200; ++i) {
    sensors::StampedPose p;
    p.t = 0.1 * i;
    p.p = i <= 100 ? Eigen::Vector3d(i, 0, 10) : Eigen::Vector3d(100, i - 100, 10);
    truth.push_back(p);
    sensors::StampedPose e = p;
    if (i > 100) {
      const Eigen::AngleAxisd yaw(M_PI / 180.0, Eigen::Vector3d::UnitZ());
      e.p = Eigen::Vector3d(100, 0, 10) + yaw * (p.p - Eigen::Vector3d(100, 0, 10));
      e.q = Eigen::Quaterniond(yaw) * p.q;
    }
    est.push_back(e);
  }
  const DriftResult r = evaluate_drift(est, truth);
  EXPECT_NEAR(r.path_length_m, 200.0, 1e-9);
  // Segments wholly on the first leg are exact; the drift is below sin(1 deg) = 1.75 %.
  EXPECT_GT(r.rpe_translation_pct, 0.1);
  EXPECT_LT(r.rpe_translation_pct, 1.75);
  EXPECT_GT(r.ate_rmse_m, 0.05);
  EXPECT_LT(r.ate_max_m, 1.75);
  EXPECT_GT(r.rpe_rotation_deg_per_m, 0.0);
}

TEST(Drift, OnePercentScaleErrorIsOnePercent) {
  const sensors::Trajectory truth = line();
  const sensors::Trajectory est = line(1.01, Eigen::Vector3d::Zero());
  const DriftResult r = evaluate_drift(est, truth);
  EXPECT_NEAR(r.rpe_translation_pct, 1.0, 1e-6);
  for (const auto& s : r.per_length) EXPECT_NEAR(s.translation_pct, 1.0, 1e-6);
  // A rigid alignment (no scale) matches the centroids and leaves 0.01 (i - 100) m at pose i.
  double sum = 0.0;
  for (int i = 0; i <= 200; ++i) sum += std::pow(0.01 * (i - 100), 2);
  EXPECT_NEAR(r.ate_rmse_m, std::sqrt(sum / 201.0), 1e-3);
  EXPECT_NEAR(r.ate_rmse_pct, 100.0 * r.ate_rmse_m / 200.0, 1e-9);
  EXPECT_NEAR(r.ate_max_m, 1.0, 0.02);
}

TEST(Drift, UnmatchedStampsAreCountedAndTooFewAreAnError) {
  const sensors::Trajectory truth = line();
  sensors::Trajectory est = line(1.0, Eigen::Vector3d::Zero());
  est[5].t += 0.05;  // between two truth stamps
  const DriftResult r = evaluate_drift(est, truth);
  EXPECT_EQ(r.unmatched, 1u);
  EXPECT_EQ(r.matched, 200u);
  sensors::Trajectory few(est.begin(), est.begin() + 2);
  EXPECT_THROW(evaluate_drift(few, truth), InputError);
  EXPECT_THROW(evaluate_drift(est, {}), InputError);
}

}  // namespace
}  // namespace georeg::odometry
