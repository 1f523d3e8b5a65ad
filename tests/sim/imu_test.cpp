// IMU and AHRS attitude simulation: ideal measurements from the true
// trajectory's derivatives, noise statistics, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "flight_fixtures.h"
#include "georeg/sim/attitude_model.h"
#include "georeg/sim/imu_model.h"
#include "georeg/geometry/so3.h"

namespace georeg::sim {
namespace {

using testing::circling_flight;

struct NavState {
  Eigen::Quaterniond q;
  Eigen::Vector3d v, p;
};

/// Strap-down integration of IMU samples [k0, k1] (trapezoidal), biases
/// removed as given. Gravity along −z.
NavState integrate(const NavState& x0, const ImuSimulation& imu, std::size_t k0, std::size_t k1, double gravity,
                   const ImuBias& b) {
  NavState x = x0;
  const Eigen::Vector3d g(0, 0, -gravity);
  for (std::size_t k = k0; k < k1; ++k) {
    const double dt = imu.samples[k + 1].t - imu.samples[k].t;
    const Eigen::Vector3d w0 = imu.samples[k].gyro - b.gyro, w1 = imu.samples[k + 1].gyro - b.gyro;
    const Eigen::Vector3d f0 = imu.samples[k].accel - b.accel, f1 = imu.samples[k + 1].accel - b.accel;
    const Eigen::Quaterniond q1 = (x.q * geometry::so3::exp(Eigen::Vector3d(0.5 * (w0 + w1) * dt))).normalized();
    const Eigen::Vector3d a0 = x.q * f0 + g, a1 = q1 * f1 + g;
    x.p += x.v * dt + (2.0 * a0 + a1) / 6.0 * dt * dt;
    x.v += 0.5 * (a0 + a1) * dt;
    x.q = q1;
  }
  return x;
}

TEST(ImuModel, HoveringLevelBodyMeasuresOnlyGravity) {
  const TrueTrajectory hover = testing::analytic_trajectory(
      [](double) { return geometry::SE3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 2, 10)); }, 0.0, 2.0);
  const sensors::ImuSample m = ideal_imu(hover, 1.0, 9.80665);
  EXPECT_NEAR(m.gyro.norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.accel.x(), 0.0, 1e-9);
  EXPECT_NEAR(m.accel.y(), 0.0, 1e-9);
  EXPECT_NEAR(m.accel.z(), 9.80665, 1e-9);  // specific force points up
}

TEST(ImuModel, TiltedStationaryBodySeesGravityInBodyFrame) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const TrueTrajectory still = testing::analytic_trajectory(
      [&](double) { return geometry::SE3d(q, Eigen::Vector3d(0, 0, 5)); }, 0.0, 2.0);
  const sensors::ImuSample m = ideal_imu(still, 1.0, 9.81);
  const Eigen::Vector3d expected = q.conjugate() * Eigen::Vector3d(0, 0, 9.81);
  EXPECT_NEAR((m.accel - expected).norm(), 0.0, 1e-9);
  EXPECT_GT(std::abs(m.accel.y()), 2.0);  // really rotated
}

TEST(ImuModel, IdealMeasurementsMatchNumericalDerivativesOfThePose) {
  const TrueTrajectory truth = circling_flight();
  const double h = 1e-4;
  for (double t : {2.0, 5.3, 11.7}) {
    const sensors::ImuSample m = ideal_imu(truth, t, 9.80665);
    const Eigen::Isometry3d T0 = truth.pose(t - h), T1 = truth.pose(t), T2 = truth.pose(t + h);
    const Eigen::Quaterniond q0(T0.linear()), q2(T2.linear());
    const Eigen::Vector3d omega = geometry::so3::log(Eigen::Quaterniond(q0.conjugate() * q2)) / (2.0 * h);
    const Eigen::Vector3d a = (T2.translation() - 2.0 * T1.translation() + T0.translation()) / (h * h);
    const Eigen::Vector3d f = Eigen::Quaterniond(T1.linear()).conjugate() * (a + Eigen::Vector3d(0, 0, 9.80665));
    EXPECT_NEAR((m.gyro - omega).norm(), 0.0, 1e-5) << "t = " << t;
    EXPECT_NEAR((m.accel - f).norm(), 0.0, 2e-3) << "t = " << t;
  }
}

TEST(ImuModel, NoiseFreeIntegrationOverOneSecondReproducesTheTruthWithinMillimetres) {
  const TrueTrajectory truth = circling_flight();
  ImuConfig c;
  c.noise = false;
  const ImuSimulation imu = simulate_imu(truth, 0.0, 20.0, c, 7);
  ASSERT_EQ(imu.samples.size(), 4001u);
  for (std::size_t k0 : {400u, 1700u, 3000u}) {
    const std::size_t k1 = k0 + 200;  // 1 s at 200 Hz
    const TrueState s0 = truth.state(imu.samples[k0].t), s1 = truth.state(imu.samples[k1].t);
    const NavState x = integrate({s0.q_map_body, s0.v_map, s0.p_map}, imu, k0, k1, c.gravity, ImuBias{});
    EXPECT_LT((x.p - s1.p_map).norm(), 1e-3) << "from sample " << k0;
    EXPECT_LT((x.v - s1.v_map).norm(), 2e-3);
    EXPECT_LT(geometry::so3::log(Eigen::Quaterniond(x.q.conjugate() * s1.q_map_body)).norm(), 1e-4);
  }
}

TEST(ImuModel, NoisyIntegrationErrorGrowsAsTheNoiseModelPredicts) {
  const TrueTrajectory truth = circling_flight(6.0);
  ImuConfig c;  // default MEMS noise
  c.gyro_noise_density *= 5.0;  // make the gyro term visible next to the accelerometer's
  const double T = 1.0, g = c.gravity;
  // Per-axis σ of the position error after T from white accel noise, accel
  // bias random walk and gyro white noise (tilt -> gravity leakage, horizontal only).
  const double var_acc = c.accel_noise_density * c.accel_noise_density * T * T * T / 3.0 +
                         c.accel_bias_random_walk * c.accel_bias_random_walk * std::pow(T, 5) / 20.0;
  const double var_gyro = g * g * c.gyro_noise_density * c.gyro_noise_density * std::pow(T, 5) / 20.0;
  double sum_h = 0.0, sum_v = 0.0;
  const int runs = 80;
  for (int seed = 0; seed < runs; ++seed) {
    const ImuSimulation imu = simulate_imu(truth, 0.0, 6.0, c, static_cast<std::uint64_t>(seed) + 100);
    const std::size_t k0 = 200, k1 = 400;
    const TrueState s0 = truth.state(imu.samples[k0].t), s1 = truth.state(imu.samples[k1].t);
    // Start from the true state and the true bias at k0 (the bias walk after it is part of the error).
    const NavState x = integrate({s0.q_map_body, s0.v_map, s0.p_map}, imu, k0, k1, g, imu.bias[k0]);
    const Eigen::Vector3d e = x.p - s1.p_map;
    sum_h += e.x() * e.x() + e.y() * e.y();
    sum_v += e.z() * e.z();
  }
  const double rms_h = std::sqrt(sum_h / (2.0 * runs)), rms_v = std::sqrt(sum_v / runs);
  const double pred_h = std::sqrt(var_acc + var_gyro), pred_v = std::sqrt(var_acc);
  EXPECT_GT(rms_h, 0.7 * pred_h);
  EXPECT_LT(rms_h, 1.4 * pred_h);
  EXPECT_GT(rms_v, 0.6 * pred_v);
  EXPECT_LT(rms_v, 1.5 * pred_v);
}

TEST(ImuModel, BiasRandomWalkHasTheConfiguredDiffusion) {
  const TrueTrajectory truth = circling_flight(40.0);
  ImuConfig c;
  c.rate_hz = 100.0;
  c.gyro_bias_random_walk = 1e-3;
  c.accel_bias_random_walk = 1e-2;
  double sg = 0.0, sa = 0.0;
  const int runs = 40;
  const double T = 40.0;
  for (int seed = 0; seed < runs; ++seed) {
    const ImuSimulation imu = simulate_imu(truth, 0.0, T, c, static_cast<std::uint64_t>(seed));
    sg += (imu.bias.back().gyro - imu.bias.front().gyro).squaredNorm();
    sa += (imu.bias.back().accel - imu.bias.front().accel).squaredNorm();
  }
  const double var_g = sg / (3.0 * runs), var_a = sa / (3.0 * runs);
  EXPECT_NEAR(var_g / (c.gyro_bias_random_walk * c.gyro_bias_random_walk * T), 1.0, 0.3);
  EXPECT_NEAR(var_a / (c.accel_bias_random_walk * c.accel_bias_random_walk * T), 1.0, 0.3);
}

TEST(ImuModel, WhiteNoiseIsDensityTimesRootRate) {
  const TrueTrajectory truth = circling_flight(30.0);
  ImuConfig c;
  c.gyro_bias_random_walk = 0.0;
  c.accel_bias_random_walk = 0.0;
  const ImuSimulation imu = simulate_imu(truth, 0.0, 30.0, c, 3);
  double sg = 0.0, sa = 0.0;
  for (std::size_t k = 0; k < imu.samples.size(); ++k) {
    const sensors::ImuSample ideal = ideal_imu(truth, imu.samples[k].t, c.gravity);
    sg += (imu.samples[k].gyro - ideal.gyro - imu.bias[k].gyro).squaredNorm();
    sa += (imu.samples[k].accel - ideal.accel - imu.bias[k].accel).squaredNorm();
  }
  const double n = 3.0 * static_cast<double>(imu.samples.size());
  EXPECT_NEAR(std::sqrt(sg / n) / (c.gyro_noise_density * std::sqrt(c.rate_hz)), 1.0, 0.05);
  EXPECT_NEAR(std::sqrt(sa / n) / (c.accel_noise_density * std::sqrt(c.rate_hz)), 1.0, 0.05);
}

TEST(ImuModel, SaturationClipsAndCounts) {
  const TrueTrajectory truth = circling_flight(5.0);
  ImuConfig c;
  c.noise = false;
  c.accel_saturation = 9.0;  // below gravity: every sample clips z
  const ImuSimulation imu = simulate_imu(truth, 0.0, 5.0, c, 1);
  EXPECT_EQ(imu.saturated, imu.samples.size());
  for (const auto& s : imu.samples) EXPECT_LE(std::abs(s.accel.z()), 9.0);
}

TEST(ImuModel, SameSeedSameSamplesOtherSeedOtherSamples) {
  const TrueTrajectory truth = circling_flight(3.0);
  const ImuConfig c;
  const ImuSimulation a = simulate_imu(truth, 0.0, 3.0, c, 11), b = simulate_imu(truth, 0.0, 3.0, c, 11),
                      d = simulate_imu(truth, 0.0, 3.0, c, 12);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].gyro, b.samples[k].gyro);
    EXPECT_EQ(a.samples[k].accel, b.samples[k].accel);
  }
  EXPECT_NE(a.samples[10].gyro, d.samples[10].gyro);
}

// ---- AHRS attitude ---------------------------------------------------------

double angle_deg(double rad) { return rad * 180.0 / M_PI; }

TEST(AttitudeModel, ErrorsHaveTheConfiguredSizeAndYawIsWorst) {
  const TrueTrajectory truth = circling_flight(600.0);
  AttitudeConfig c;
  c.rate_hz = 10.0;
  c.yaw_tau_s = 20.0;
  c.roll_pitch_tau_s = 5.0;
  const AttitudeSimulation a = simulate_attitude(truth, 0.0, 600.0, c, 0.0, 5);
  double s_roll = 0.0, s_pitch = 0.0, s_yaw = 0.0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const Eigen::Quaterniond qt = truth.state(a.samples[k].t).q_map_body;
    // Reported = Rz(δψ) Ry(δθ) Rx(δφ) truth: recover the error rotation.
    const Eigen::Matrix3d E = (a.samples[k].q_enu_body * qt.conjugate()).toRotationMatrix();
    const double yaw = std::atan2(E(1, 0), E(0, 0));
    const double pitch = -std::asin(E(2, 0));
    const double roll = std::atan2(E(2, 1), E(2, 2));
    s_roll += roll * roll;
    s_pitch += pitch * pitch;
    s_yaw += yaw * yaw;
  }
  const double n = static_cast<double>(a.samples.size());
  const double expect_rp = std::hypot(c.roll_pitch_sigma_deg, c.white_noise_deg);
  const double expect_yaw = std::hypot(c.yaw_sigma_deg, c.white_noise_deg);
  EXPECT_NEAR(angle_deg(std::sqrt(s_roll / n)), expect_rp, 0.25 * expect_rp);
  EXPECT_NEAR(angle_deg(std::sqrt(s_pitch / n)), expect_rp, 0.25 * expect_rp);
  EXPECT_NEAR(angle_deg(std::sqrt(s_yaw / n)), expect_yaw, 0.25 * expect_yaw);
}

TEST(AttitudeModel, ReportsEnuWithTheMeridianConvergenceRemoved) {
  const TrueTrajectory truth = circling_flight(5.0);
  AttitudeConfig c;
  c.roll_pitch_sigma_deg = c.yaw_sigma_deg = c.white_noise_deg = 0.0;
  const double gamma = 0.1;
  const AttitudeSimulation a = simulate_attitude(truth, 0.0, 5.0, c, gamma, 1);
  for (std::size_t k = 0; k < a.samples.size(); k += 25) {
    const Eigen::Quaterniond qt = truth.state(a.samples[k].t).q_map_body;
    EXPECT_NEAR(std::remainder(yaw_of(a.samples[k].q_enu_body) - (yaw_of(qt) - gamma), 2 * M_PI), 0.0, 1e-9);
  }
}

TEST(AttitudeModel, WithoutMagnetometerYawIsZeroAndTiltIsKept) {
  const TrueTrajectory truth = circling_flight(5.0);
  AttitudeConfig c;
  c.has_magnetometer = false;
  c.roll_pitch_sigma_deg = c.white_noise_deg = 0.0;
  const AttitudeSimulation a = simulate_attitude(truth, 0.0, 5.0, c, 0.0, 1);
  for (std::size_t k = 0; k < a.samples.size(); k += 10) {
    EXPECT_NEAR(yaw_of(a.samples[k].q_enu_body), 0.0, 1e-9);
    // Gravity direction in the body frame is the truth's.
    const Eigen::Quaterniond qt = truth.state(a.samples[k].t).q_map_body;
    const Eigen::Vector3d up_true = qt.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up_rep = a.samples[k].q_enu_body.conjugate() * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR((up_true - up_rep).norm(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace georeg::sim
