// GNSS error model: bias, multipath vs blocked sky, outliers, drop-outs,
// optimistic covariance, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "flight_fixtures.h"
#include "georeg/common/error.h"
#include "georeg/sim/gnss_model.h"

namespace georeg::sim {
namespace {

using testing::straight_flight;

GnssConfig quiet() {
  GnssConfig c;
  c.dropout_share = 0.0;
  c.outlier_share = 0.0;
  return c;
}

SkyQuery open_sky() {
  return [](const Eigen::Vector3d&) { return SkyView{}; };
}

TEST(GnssModel, BiasAndWhiteNoiseHaveTheConfiguredSigma) {
  const double T = 4000.0;
  const TrueTrajectory truth = straight_flight(T, 0.1);
  GnssConfig c = quiet();
  c.rate_hz = 2.0;
  c.bias_tau_s = 10.0;
  const auto epochs = simulate_gnss(truth, 0.0, T, c, open_sky(), 1);
  double bx = 0, by = 0, bz = 0, nx = 0, nz = 0;
  for (const auto& e : epochs) {
    bx += e.bias.x() * e.bias.x();
    by += e.bias.y() * e.bias.y();
    bz += e.bias.z() * e.bias.z();
    nx += e.noise.x() * e.noise.x();
    nz += e.noise.z() * e.noise.z();
    EXPECT_EQ(e.multipath.norm(), 0.0);
    EXPECT_FALSE(e.is_outlier);
    // The measurement is the truth plus the parts.
    EXPECT_NEAR((e.measured_map() - e.antenna_map - (e.bias + e.noise)).norm(), 0.0, 1e-9);
  }
  const double n = static_cast<double>(epochs.size());
  EXPECT_NEAR(std::sqrt(bx / n), c.bias_horizontal_sigma_m, 0.12 * c.bias_horizontal_sigma_m);
  EXPECT_NEAR(std::sqrt(by / n), c.bias_horizontal_sigma_m, 0.12 * c.bias_horizontal_sigma_m);
  EXPECT_NEAR(std::sqrt(bz / n), c.bias_vertical_sigma_m, 0.12 * c.bias_vertical_sigma_m);
  EXPECT_NEAR(std::sqrt(nx / n), c.noise_horizontal_m, 0.05 * c.noise_horizontal_m);
  EXPECT_NEAR(std::sqrt(nz / n), c.noise_vertical_m, 0.05 * c.noise_vertical_m);
  EXPECT_GT(bz + nz, 2.0 * (bx + nx));  // heights noisier than horizontal
}

TEST(GnssModel, BiasIsSlowlyVarying) {
  const TrueTrajectory truth = straight_flight(600.0, 0.1);
  GnssConfig c = quiet();
  c.bias_tau_s = 300.0;
  const auto e = simulate_gnss(truth, 0.0, 600.0, c, open_sky(), 2);
  // Over one epoch (0.2 s) the bias moves by σ·sqrt(2·dt/τ) ~ 0.04 σ, never by σ.
  double max_step = 0.0;
  for (std::size_t k = 1; k < e.size(); ++k) max_step = std::max(max_step, (e[k].bias - e[k - 1].bias).norm());
  EXPECT_LT(max_step, 0.3 * c.bias_vertical_sigma_m);
}

TEST(GnssModel, MultipathGrowsWhereTheSkyIsBlockedAndPointsAwayFromTheFacade) {
  // Flight along x at 2 m/s for 200 s: open sky for x < 200 m, a canyon
  // blocking 70 % of the sky with the facade to the east (+x side) after.
  const TrueTrajectory truth = straight_flight(200.0, 2.0);
  GnssConfig c = quiet();
  const SkyQuery sky = [](const Eigen::Vector3d& p) {
    SkyView v;
    if (p.x() > 200.0) {
      v.blocked_fraction = 0.7;
      v.blocked_direction = Eigen::Vector2d(0.8, 0.0);
    }
    return v;
  };
  const auto epochs = simulate_gnss(truth, 0.0, 200.0, c, sky, 3);
  double open_max = 0.0, canyon_sum = 0.0, canyon_max = 0.0, canyon_x = 0.0;
  std::size_t canyon_n = 0;
  for (const auto& e : epochs) {
    const double m = e.multipath.head<2>().norm();
    if (e.antenna_map.x() < 200.0) open_max = std::max(open_max, m);
    if (e.antenna_map.x() > 260.0) {  // settled (τ = 8 s at 2 m/s: 16 m; 60 m > 3τ)
      canyon_sum += m;
      canyon_max = std::max(canyon_max, m);
      canyon_x += e.multipath.x();
      ++canyon_n;
    }
  }
  ASSERT_GT(canyon_n, 100u);
  EXPECT_EQ(open_max, 0.0);
  EXPECT_GT(canyon_sum / canyon_n, 0.6 * c.multipath_max_m);
  EXPECT_GT(canyon_max, 0.8 * c.multipath_max_m);
  EXPECT_LE(canyon_max, c.multipath_max_m + 1e-9);  // the random variation never exceeds the maximum
  EXPECT_LT(canyon_x / canyon_n, -0.3 * c.multipath_max_m);  // pushed away from the east facade
}

TEST(GnssModel, MultipathTargetRampsBetweenOnsetAndFull) {
  const GnssConfig c;
  EXPECT_EQ(multipath_target(0.0, c), 0.0);
  EXPECT_EQ(multipath_target(c.multipath_onset_fraction, c), 0.0);
  EXPECT_DOUBLE_EQ(multipath_target(c.multipath_full_fraction, c), c.multipath_max_m);
  EXPECT_DOUBLE_EQ(multipath_target(1.0, c), c.multipath_max_m);
  const double mid = 0.5 * (c.multipath_onset_fraction + c.multipath_full_fraction);
  EXPECT_NEAR(multipath_target(mid, c), 0.5 * c.multipath_max_m, 1e-9);
  EXPECT_LT(multipath_target(mid - 0.05, c), multipath_target(mid, c));
}

TEST(GnssModel, OutlierShareAndMagnitudeMatchTheConfig) {
  const double T = 3000.0;
  const TrueTrajectory truth = straight_flight(T, 0.1);
  GnssConfig c = quiet();
  c.outlier_share = 0.7;
  c.outlier_burst_s = 8.0;
  const auto epochs = simulate_gnss(truth, 0.0, T, c, open_sky(), 4);
  std::size_t outliers = 0, bursts = 0;
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    const auto& e = epochs[k];
    if (!e.is_outlier) {
      EXPECT_EQ(e.outlier.norm(), 0.0);
      continue;
    }
    ++outliers;
    if (k == 0 || !epochs[k - 1].is_outlier) ++bursts;
    const double h = e.outlier.head<2>().norm();
    EXPECT_GT(h, 0.9 * c.outlier_min_m);
    EXPECT_LT(h, 1.1 * c.outlier_max_m);
  }
  const double share = static_cast<double>(outliers) / epochs.size();
  EXPECT_NEAR(share, c.outlier_share, 0.06);
  const double mean_burst = static_cast<double>(outliers) / bursts / c.rate_hz;
  EXPECT_NEAR(mean_burst, c.outlier_burst_s, 0.3 * c.outlier_burst_s);
}

TEST(GnssModel, DropoutsAtTheConfiguredShareAndWhereTheSkyIsClosed) {
  const double T = 3000.0;
  const TrueTrajectory truth = straight_flight(T, 0.1);
  GnssConfig c = quiet();
  c.dropout_share = 0.1;
  const SkyQuery sky = [](const Eigen::Vector3d& p) {
    SkyView v;
    v.blocked_fraction = p.x() > 250.0 ? 0.95 : 0.0;  // the last 500 s: under a roof
    return v;
  };
  const auto epochs = simulate_gnss(truth, 0.0, T, c, sky, 5);
  std::size_t open = 0, open_lost = 0;
  for (const auto& e : epochs) {
    if (e.antenna_map.x() > 250.0) {
      EXPECT_FALSE(e.has_fix);
    } else {
      ++open;
      if (!e.has_fix) ++open_lost;
    }
  }
  EXPECT_NEAR(static_cast<double>(open_lost) / open, c.dropout_share, 0.04);
}

TEST(GnssModel, ReportedSigmaIsOptimistic) {
  const double T = 2000.0;
  const TrueTrajectory truth = straight_flight(T, 0.1);
  GnssConfig c = quiet();
  c.bias_tau_s = 20.0;
  const SkyQuery sky = [](const Eigen::Vector3d&) {
    SkyView v;
    v.blocked_fraction = 0.4;
    return v;
  };
  const auto epochs = simulate_gnss(truth, 0.0, T, c, sky, 6);
  double eh = 0.0, rh = 0.0;
  for (const auto& e : epochs) {
    const Eigen::Vector3d err = e.error();
    eh += 0.5 * err.head<2>().squaredNorm();
    rh += e.reported_sigma_h * e.reported_sigma_h;
    EXPECT_GT(e.reported_sigma_v, e.reported_sigma_h);
  }
  const double n = static_cast<double>(epochs.size());
  EXPECT_LT(std::sqrt(rh / n), 0.6 * std::sqrt(eh / n));  // optimistic
  EXPECT_GT(std::sqrt(rh / n), 0.1 * std::sqrt(eh / n));  // but not absurd
}

TEST(GnssModel, LeverArmIsAppliedInTheBodyFrame) {
  const TrueTrajectory truth = testing::analytic_trajectory(
      [](double) {
        return geometry::SE3d(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())),
                              Eigen::Vector3d(10, 20, 30));
      },
      0.0, 2.0);
  GnssConfig c = quiet();
  c.lever_arm_m = Eigen::Vector3d(1.0, 0.0, 0.5);
  const auto e = simulate_gnss(truth, 0.0, 1.0, c, open_sky(), 1);
  EXPECT_NEAR((e[0].antenna_map - Eigen::Vector3d(10, 21, 30.5)).norm(), 0.0, 1e-6);
}

TEST(GnssModel, SameSeedSameFixes) {
  const TrueTrajectory truth = straight_flight(50.0);
  GnssConfig c;
  c.outlier_share = 0.2;
  const auto a = simulate_gnss(truth, 0.0, 50.0, c, open_sky(), 9);
  const auto b = simulate_gnss(truth, 0.0, 50.0, c, open_sky(), 9);
  const auto d = simulate_gnss(truth, 0.0, 50.0, c, open_sky(), 10);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].error(), b[k].error());
    EXPECT_EQ(a[k].has_fix, b[k].has_fix);
  }
  EXPECT_NE(a[5].error(), d[5].error());
}

TEST(GnssModel, InconsistentConfigNamesTheField) {
  GnssConfig c;
  c.multipath_onset_fraction = 0.7;
  c.multipath_full_fraction = 0.5;
  try {
    check_consistency(c, "scenario.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gnss.multipath_onset_fraction"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace georeg::sim
