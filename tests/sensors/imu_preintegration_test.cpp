#include "georeg/sensors/imu_preintegration.h"

#include <gtest/gtest.h>

#include <random>

#include "georeg/common/error.h"

using namespace georeg;
using sensors::ImuPreintegration;
using sensors::ImuSample;
using Eigen::Vector3d;

namespace {

const Vector3d kGravity(0, 0, -9.80665);

// Analytic motion: constant body rate w, world acceleration a(t) = [sin t, cos 2t, 0.3].
struct Motion {
  Eigen::Quaterniond R0 = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()));
  Vector3d w{0.2, -0.4, 0.7};
  Vector3d v0{1.0, -0.5, 0.2};
  Vector3d p0{3.0, 4.0, 5.0};
  Eigen::Quaterniond R(double t) const { return R0 * geometry::so3::exp<double>(Vector3d(w * t)); }
  Vector3d a(double t) const { return {std::sin(t), std::cos(2 * t), 0.3}; }
  Vector3d v(double t) const { return v0 + Vector3d(1 - std::cos(t), 0.5 * std::sin(2 * t), 0.3 * t); }
  Vector3d p(double t) const {
    return p0 + v0 * t + Vector3d(t - std::sin(t), 0.25 * (1 - std::cos(2 * t)), 0.15 * t * t);
  }
  Vector3d accel(double t) const { return R(t).conjugate() * (a(t) - kGravity); }
};

}  // namespace

TEST(ImuPreintegration, DeltasMatchAnalyticMotion) {
  const Motion m;
  const double dt = 1e-3, T = 1.0;
  ImuPreintegration pre(Vector3d::Zero(), Vector3d::Zero(), {});
  for (double t = 0; t < T - 1e-12; t += dt) pre.integrate(dt, m.w, m.accel(t + 0.5 * dt));
  const Eigen::Quaterniond Ri = m.R(0);
  const Eigen::Quaterniond dR_true = Ri.conjugate() * m.R(T);
  const Vector3d dv_true = Ri.conjugate() * (m.v(T) - m.v(0) - kGravity * T);
  const Vector3d dp_true = Ri.conjugate() * (m.p(T) - m.p(0) - m.v(0) * T - 0.5 * kGravity * T * T);
  EXPECT_NEAR(pre.dt(), T, 1e-9);
  EXPECT_LT(geometry::so3::log<double>(Eigen::Quaterniond(dR_true.conjugate() * pre.dR())).norm(), 1e-9);
  EXPECT_LT((pre.dv() - dv_true).norm(), 1e-4);
  EXPECT_LT((pre.dp() - dp_true).norm(), 1e-4);
  // And the residual at the true states is ~0.
  const auto r = pre.residual<double>(m.R(0), m.p(0), m.v(0), m.R(T), m.p(T), m.v(T), Vector3d::Zero(),
                                      Vector3d::Zero(), kGravity);
  EXPECT_LT(r.norm(), 2e-4);
}

TEST(ImuPreintegration, BiasJacobiansCorrectToFirstOrder) {
  const Motion m;
  const Vector3d bg_true(0.01, -0.02, 0.015), ba_true(0.05, 0.08, -0.06);
  const double dt = 1e-3, T = 0.5;
  ImuPreintegration pre(Vector3d::Zero(), Vector3d::Zero(), {});
  for (double t = 0; t < T - 1e-12; t += dt) {
    pre.integrate(dt, m.w + bg_true, m.accel(t + 0.5 * dt) + ba_true);
  }
  const auto r_uncorrected = pre.residual<double>(m.R(0), m.p(0), m.v(0), m.R(T), m.p(T), m.v(T),
                                                  Vector3d::Zero(), Vector3d::Zero(), kGravity);
  const auto r_corrected = pre.residual<double>(m.R(0), m.p(0), m.v(0), m.R(T), m.p(T), m.v(T),
                                                bg_true, ba_true, kGravity);
  EXPECT_GT(r_uncorrected.norm(), 1e-2);
  // Second-order remainder only: |b|^2 T^2 scale.
  EXPECT_LT(r_corrected.norm(), 1e-2 * r_uncorrected.norm());
}

TEST(ImuPreintegration, CovarianceMatchesMonteCarlo) {
  sensors::ImuNoise noise;
  noise.gyro_noise_density = 0.01;
  noise.accel_noise_density = 0.1;
  const double dt = 0.005;
  const int steps = 100, runs = 1500;
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  const Motion m;
  ImuPreintegration ref(Vector3d::Zero(), Vector3d::Zero(), noise);
  for (int k = 0; k < steps; ++k) ref.integrate(dt, m.w, m.accel(k * dt));
  Eigen::Matrix<double, 9, 9> sample = Eigen::Matrix<double, 9, 9>::Zero();
  for (int r = 0; r < runs; ++r) {
    ImuPreintegration pre(Vector3d::Zero(), Vector3d::Zero(), noise);
    for (int k = 0; k < steps; ++k) {
      const Vector3d ng(n01(rng), n01(rng), n01(rng)), na(n01(rng), n01(rng), n01(rng));
      pre.integrate(dt, m.w + ng * noise.gyro_noise_density / std::sqrt(dt),
                    m.accel(k * dt) + na * noise.accel_noise_density / std::sqrt(dt));
    }
    Eigen::Matrix<double, 9, 1> e;
    e.segment<3>(0) = pre.dp() - ref.dp();
    e.segment<3>(3) = geometry::so3::log<double>(Eigen::Quaterniond(ref.dR().conjugate() * pre.dR()));
    e.segment<3>(6) = pre.dv() - ref.dv();
    sample += e * e.transpose() / runs;
  }
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(sample(i, i), ref.covariance()(i, i), 0.15 * ref.covariance()(i, i)) << "diag " << i;
  }
}

TEST(Preintegrate, ClipsWindowAndRejectsGapsAndCoverage) {
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 200; ++k) imu.push_back({k * 0.005, Vector3d(0, 0, 0.1), Vector3d(0, 0, 9.80665)});
  const auto pre = sensors::preintegrate(imu, 0.0123, 0.7777, Vector3d::Zero(), Vector3d::Zero(), {});
  EXPECT_NEAR(pre.dt(), 0.7777 - 0.0123, 1e-12);
  EXPECT_NEAR(geometry::so3::log<double>(pre.dR()).z(), 0.1 * (0.7777 - 0.0123), 1e-12);
  EXPECT_THROW(sensors::preintegrate(imu, 0.5, 1.5, Vector3d::Zero(), Vector3d::Zero(), {}), InputError);
  EXPECT_THROW(sensors::preintegrate(imu, 0.5, 0.5, Vector3d::Zero(), Vector3d::Zero(), {}), InputError);
  auto gappy = imu;
  gappy.erase(gappy.begin() + 50, gappy.begin() + 80);  // 0.15 s gap
  try {
    sensors::preintegrate(gappy, 0.1, 0.9, Vector3d::Zero(), Vector3d::Zero(), {});
    FAIL() << "gap not detected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gap"), std::string::npos) << e.what();
  }
}
