#include "georeg/odometry/external_odometry.h"

#include <gtest/gtest.h>

#include "georeg/common/error.h"
#include "synthetic_world.h"

namespace georeg::odometry {
namespace {

sensors::StampedPose stamped(const Eigen::Isometry3d& T, double t) {
  sensors::StampedPose p;
  p.t = t;
  p.p = T.translation();
  p.q = Eigen::Quaterniond(T.linear());
  return p;
}

TEST(ExternalOdometry, InterpolatesPosesAndRefusesGaps) {
  sensors::Trajectory tr;
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity(), B = Eigen::Isometry3d::Identity();
  B.translation() = Eigen::Vector3d(2.0, 0.0, 0.0);
  B.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  tr.push_back(stamped(A, 1.0));
  tr.push_back(stamped(B, 1.2));
  tr.push_back(stamped(B, 5.0));
  const auto mid = interpolate_pose(tr, 1.05, 0.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid->linear()).angle(), 0.05, 1e-12);
  EXPECT_TRUE(interpolate_pose(tr, 1.2, 0.5).has_value());
  EXPECT_FALSE(interpolate_pose(tr, 3.0, 0.5).has_value());  // in a 3.8 s gap
  EXPECT_FALSE(interpolate_pose(tr, 0.9, 0.5).has_value());
  EXPECT_FALSE(interpolate_pose(tr, 5.1, 0.5).has_value());
}

TEST(ExternalOdometry, PosesKeyframesAndDeskewFromTheTrajectory) {
  const test::World world = test::street_world();
  test::Motion m;
  m.v0 = Eigen::Vector3d(3.0, 0.0, 0.0);
  m.amp.setZero();
  m.yaw_rate = 0.5;
  const Eigen::Isometry3d T_bl = test::test_T_body_lidar();
  sensors::Trajectory poses;
  for (int k = 0; k <= 60; ++k) poses.push_back(stamped(m.pose(0.05 * k), 0.05 * k));
  const auto imu = m.imu_samples(0.0, 3.0, 200.0);
  KeyframeConfig kc;  // every metre / 5 deg: the 9 m test flight crosses many keyframes
  kc.min_translation_m = 1.0;
  kc.min_rotation_deg = 5.0;
  ExternalOdometry ext(poses, "ext.tum", {}, kc, ScanPreparationConfig{}, true, T_bl, imu);
  test::LidarSpec spec;
  std::size_t keyframes = 0;
  Eigen::Isometry3d T_kf = Eigen::Isometry3d::Identity();
  for (std::size_t k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    const auto scan = test::simulate_scan(world, [&](double x) { return m.pose(x); }, T_bl, t, spec, k, k);
    const ProcessedScan ps = ext.process(scan);
    ASSERT_FALSE(ps.skipped);
    EXPECT_LT((ps.odom.T_odom_body.translation() - m.p(t)).norm(), 1e-9);
    if (k > 0) {
      EXPECT_TRUE(ps.odom.has_T_o);
      EXPECT_LT((ps.odom.T_o.matrix() - (T_kf.inverse() * ps.odom.T_odom_body).matrix()).norm(), 1e-9);
      ASSERT_TRUE(ps.odom.imu.has_value());
      EXPECT_NEAR(ps.odom.imu->dt(), 0.1, 1e-9);
      EXPECT_NEAR(std::sqrt(ps.odom.cov_T_o(0, 0)), 0.02, 1e-12);
    }
    if (ps.odom.keyframe) {
      ++keyframes;
      T_kf = ps.odom.T_odom_body;
    }
    // Deskewed with the trajectory's (constant-twist) motion: points lie on the world surfaces.
    std::size_t far = 0;
    for (const auto& p : ps.points_body.xyz)
      if (world.distance(m.pose(t) * p.cast<double>()) > 0.01) ++far;
    EXPECT_LT(far, ps.points_body.size() / 100) << "scan " << k;
  }
  // 3 m/s, 0.5 rad/s: 28.6 deg/s -> a keyframe at least every 2nd scan (5 deg).
  EXPECT_GE(keyframes, 10u);
  // Beyond the trajectory: skipped.
  const auto late = test::simulate_scan(world, [&](double x) { return m.pose(x); }, T_bl, 3.5, spec, 1, 99);
  const ProcessedScan ps = ext.process(late);
  EXPECT_TRUE(ps.skipped);
  EXPECT_EQ(ps.reason, SkipReason::kNoPose);
  EXPECT_THROW(ExternalOdometry({}, "empty.tum", {}, {}, {}, true, T_bl, imu), InputError);
}

}  // namespace
}  // namespace georeg::odometry
