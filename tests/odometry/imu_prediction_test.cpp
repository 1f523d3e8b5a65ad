#include "georeg/odometry/imu_prediction.h"

#include <gtest/gtest.h>

#include "synthetic_world.h"

namespace georeg::odometry {
namespace {

const Eigen::Vector3d kG(0.0, 0.0, -9.80665);

test::Motion moving() {
  test::Motion m;
  m.v0 = Eigen::Vector3d(2.0, -1.0, 0.3);
  m.a0 = Eigen::Vector3d(0.2, 0.1, -0.05);
  m.yaw_rate = 0.4;
  m.tilt = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  return m;
}

TEST(ImuPrediction, PredictsTheTrueState) {
  const test::Motion m = moving();
  const auto imu = m.imu_samples(0.0, 2.0, 1000.0);
  const double ti = 0.5, tj = 0.6;
  const auto pre = sensors::preintegrate(imu, ti, tj, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {});
  NavState s;
  s.T_odom_body = m.pose(ti);
  s.v_odom = m.v(ti);
  const NavState p = predict(s, pre, kG);
  EXPECT_LT((p.T_odom_body.translation() - m.p(tj)).norm(), 2e-4);
  EXPECT_LT((p.v_odom - m.v(tj)).norm(), 2e-3);
  EXPECT_LT(Eigen::Quaterniond(p.T_odom_body.linear()).angularDistance(m.q(tj)), 1e-6);
  // A wrong start velocity shows up: the check is sensitive.
  s.v_odom += Eigen::Vector3d(0.5, 0.0, 0.0);
  EXPECT_GT((predict(s, pre, kG).T_odom_body.translation() - m.p(tj)).norm(), 0.04);
}

TEST(ImuPrediction, VelocityFromTwoRegisteredPoses) {
  const test::Motion m = moving();
  const auto imu = m.imu_samples(0.0, 2.0, 1000.0);
  const double ti = 0.3, tj = 0.8;
  const auto pre = sensors::preintegrate(imu, ti, tj, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {});
  const auto [vi, vj] = velocity_from_poses(m.pose(ti), m.pose(tj), pre, kG);
  EXPECT_LT((vi - m.v(ti)).norm(), 2e-3);
  EXPECT_LT((vj - m.v(tj)).norm(), 2e-3);
}

TEST(ImuPrediction, GyroBiasCorrectionRecoversABias) {
  const test::Motion m = moving();
  auto imu = m.imu_samples(0.0, 2.0, 200.0);
  const Eigen::Vector3d bias(0.01, -0.02, 0.005);
  for (auto& s : imu) s.gyro += bias;
  const double ti = 0.2, tj = 0.7;
  const auto pre = sensors::preintegrate(imu, ti, tj, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {});
  const Eigen::Vector3d d = gyro_bias_correction(m.q(ti), m.q(tj), pre);
  EXPECT_LT((d - bias).norm(), 1e-4) << d.transpose();
  // Starting from the true bias, no correction is asked for.
  const auto pre_b = sensors::preintegrate(imu, ti, tj, bias, Eigen::Vector3d::Zero(), {});
  EXPECT_LT(gyro_bias_correction(m.q(ti), m.q(tj), pre_b).norm(), 1e-6);
}

}  // namespace
}  // namespace georeg::odometry
