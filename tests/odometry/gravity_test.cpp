#include "georeg/odometry/gravity.h"

#include <gtest/gtest.h>

#include "georeg/common/error.h"
#include "synthetic_world.h"

namespace georeg::odometry {
namespace {

std::vector<sensors::ImuSample> static_imu(const Eigen::Quaterniond& q_odom_body, double g, double t0 = 0.0) {
  std::vector<sensors::ImuSample> imu;
  for (int k = 0; k < 200; ++k) {
    sensors::ImuSample s;
    s.t = t0 + 0.005 * k;
    s.accel = q_odom_body.conjugate() * Eigen::Vector3d(0.0, 0.0, g);
    imu.push_back(s);
  }
  return imu;
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

TEST(Gravity, RollAndPitchFromTheAccelerometerYawZero) {
  const Eigen::Quaterniond q_true = Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ())) *
                                    Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY())) *
                                    Eigen::Quaterniond(Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitX()));
  const auto imu = static_imu(q_true, 9.80665);
  const Eigen::Quaterniond q = initial_attitude(imu, 0.0, GravityInitConfig{});
  // Gravity direction agrees ...
  const Eigen::Vector3d up_body_true = q_true.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_body = q.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((up_body - up_body_true).norm(), 1e-9);
  // ... the heading is 0, and only the yaw differs from the truth.
  EXPECT_NEAR(heading(q), 0.0, 1e-9);
  EXPECT_LT(angle_between(remove_yaw(q_true), q), 1e-9);
}

TEST(Gravity, YawFromAttitude) {
  const Eigen::Quaterniond q_true = Eigen::Quaterniond(Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitZ())) *
                                    Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  const auto imu = static_imu(q_true, 9.80665, 10.0);
  std::vector<sensors::AttitudeSample> att{{9.0, q_true}, {11.0, q_true}};
  GravityInitConfig c;
  c.yaw = InitialYaw::kAttitude;
  const Eigen::Quaterniond q = initial_attitude(imu, 10.0, c, &att);
  EXPECT_LT(angle_between(q, q_true), 1e-9);
  EXPECT_THROW(initial_attitude(imu, 10.0, c, nullptr), InputError);
}

TEST(Gravity, RefusesMissingSamplesAndWrongUnits) {
  const auto imu = static_imu(Eigen::Quaterniond::Identity(), 9.80665);
  EXPECT_THROW(initial_attitude(imu, 5.0, GravityInitConfig{}), InputError);  // no sample after t0
  const auto in_g = static_imu(Eigen::Quaterniond::Identity(), 1.0);       // accelerometer in g, not m/s²
  try {
    initial_attitude(in_g, 0.0, GravityInitConfig{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m/s^2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace georeg::odometry
