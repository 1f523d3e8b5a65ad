#include "georeg/odometry/deskew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "georeg/common/error.h"
#include "synthetic_world.h"

namespace georeg::odometry {
namespace {

using test::LidarSpec;
using test::Motion;
using test::World;

// Distances of the points (body frame at t0) to the world surfaces, via the true pose at t0.
std::vector<double> surface_errors(const World& w, const Eigen::Isometry3d& T_w_b0, const sensors::PointCloud& c) {
  std::vector<double> e;
  for (const auto& p : c.xyz) e.push_back(w.distance(T_w_b0 * p.cast<double>()));
  std::sort(e.begin(), e.end());
  return e;
}

double quantile(const std::vector<double>& sorted, double q) {
  return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
}

struct Fixture {
  World world = test::street_world();
  Motion motion;
  Eigen::Isometry3d T_bl = test::test_T_body_lidar();
  LidarSpec spec;
  double stamp = 0.5;
  Fixture() {
    motion.v0 = Eigen::Vector3d(3.0, 0.0, 0.0);
    motion.yaw_rate = 60.0 * M_PI / 180.0;  // 60 deg/s
    motion.tilt = Eigen::Quaterniond(Eigen::AngleAxisd(0.08, Eigen::Vector3d(1.0, 0.3, 0.0).normalized()));
  }
  sensors::Scan scan(double noise = 0.0) const {
    LidarSpec s = spec;
    s.noise_sigma = noise;
    return test::simulate_scan(world, [&](double t) { return motion.pose(t); }, T_bl, stamp, s, 3);
  }
  ScanMotion imu_motion(const sensors::Scan& sc) const {
    const auto imu = motion.imu_samples(0.0, 1.0, 200.0);
    const Eigen::Matrix3d R0 = motion.q(stamp).toRotationMatrix();
    const double t_end = stamp + *std::max_element(sc.cloud.time_s.begin(), sc.cloud.time_s.end());
    return imu_scan_motion(imu, stamp, t_end, R0.transpose() * motion.v(stamp),
                           R0.transpose() * Eigen::Vector3d(0, 0, -motion.gravity), Eigen::Vector3d::Zero(),
                           Eigen::Vector3d::Zero());
  }
};

TEST(Deskew, RotatingTranslatingScanMatchesStaticGeometryWithImu) {
  Fixture f;
  const sensors::Scan sc = f.scan();
  ASSERT_GT(sc.cloud.size(), 5000u);
  const ScanMotion m = f.imu_motion(sc);
  DeskewStats st;
  const sensors::PointCloud out = deskew(sc.cloud, f.T_bl, m, &st);
  EXPECT_EQ(st.points, sc.cloud.size());
  EXPECT_EQ(st.time_outside, 0u);
  EXPECT_TRUE(st.has_time);
  ASSERT_EQ(out.size(), sc.cloud.size());
  EXPECT_EQ(out.label, sc.cloud.label);  // other fields carried along
  const auto e = surface_errors(f.world, f.motion.pose(f.stamp), out);
  EXPECT_LT(quantile(e, 0.5), 1e-3);
  EXPECT_LT(quantile(e, 0.99), 5e-3);

  // Without motion compensation the same scan is smeared (most points lie on
  // the ground and walls nearly parallel to the motion, so the median moves
  // less than the far ends of the sweep): the test can tell.
  const sensors::PointCloud raw = deskew(sc.cloud, f.T_bl, ScanMotion::identity(f.stamp));
  const auto e_raw = surface_errors(f.world, f.motion.pose(f.stamp), raw);
  EXPECT_GT(quantile(e_raw, 0.5), 50.0 * quantile(e, 0.5));
  EXPECT_GT(quantile(e_raw, 0.9), 0.5);
}

TEST(Deskew, WithinRangeNoiseOfTheStaticScan) {
  Fixture f;
  const double sigma = 0.01;
  const sensors::Scan sc = f.scan(sigma);
  const sensors::PointCloud out = deskew(sc.cloud, f.T_bl, f.imu_motion(sc));
  const auto e = surface_errors(f.world, f.motion.pose(f.stamp), out);
  // |N(0, σ)|: median 0.674 σ, 99 % below 2.58 σ (plus corners where the nearest surface differs).
  EXPECT_LT(quantile(e, 0.5), 0.8 * sigma);
  EXPECT_LT(quantile(e, 0.99), 3.0 * sigma);
}

TEST(Deskew, ConstantVelocityInterpolationBetweenTwoPoses) {
  Fixture f;
  f.motion.amp.setZero();  // constant linear and angular velocity: interpolation is exact
  const sensors::Scan sc = f.scan();
  const double t1 = f.stamp + 0.1;
  const ScanMotion m = interpolated_motion(f.motion.pose(f.stamp), f.stamp, f.motion.pose(t1), t1, t1);
  const auto e = surface_errors(f.world, f.motion.pose(f.stamp), deskew(sc.cloud, f.T_bl, m));
  EXPECT_LT(quantile(e, 0.99), 2e-3);
  // Extrapolation beyond t1 follows the same twist.
  const double tm = f.stamp + 0.05;
  const ScanMotion half = interpolated_motion(f.motion.pose(f.stamp), f.stamp, f.motion.pose(tm), tm, t1);
  const Eigen::Isometry3d T_true = f.motion.pose(f.stamp).inverse() * f.motion.pose(t1);
  const Eigen::Isometry3d T_ext = half.at(t1);
  EXPECT_LT((T_true.translation() - T_ext.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(T_true.linear().transpose() * T_ext.linear()).angle(), 1e-9);
}

TEST(Deskew, MotionInterpolatesAndClamps) {
  ScanMotion m = ScanMotion::identity(1.0);
  m.t.push_back(2.0);
  m.q_b0_b.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())));
  m.p_b0_b.push_back(Eigen::Vector3d(2.0, 0.0, 0.0));
  const Eigen::Isometry3d mid = m.at(1.25);
  EXPECT_NEAR(mid.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid.linear()).angle(), 0.1, 1e-12);
  EXPECT_NEAR(m.at(5.0).translation().x(), 2.0, 1e-12);
  EXPECT_NEAR(m.at(0.0).translation().x(), 0.0, 1e-12);
}

TEST(Deskew, PointTimesOutsideTheMotionAreCounted) {
  Fixture f;
  sensors::Scan sc = f.scan();
  const ScanMotion m = f.imu_motion(sc);
  sc.cloud.time_s[0] = -0.5f;
  sc.cloud.time_s[1] = 3.0f;
  DeskewStats st;
  deskew(sc.cloud, f.T_bl, m, &st);
  EXPECT_EQ(st.time_outside, 2u);
}

TEST(Deskew, CloudWithoutTimesOnlyGetsTheExtrinsic) {
  Fixture f;
  sensors::Scan sc = f.scan();
  sc.cloud.time_s.clear();
  DeskewStats st;
  const auto out = deskew(sc.cloud, f.T_bl, f.imu_motion(f.scan()), &st);
  EXPECT_FALSE(st.has_time);
  EXPECT_NEAR((out.xyz[10].cast<double>() - f.T_bl * sc.cloud.xyz[10].cast<double>()).norm(), 0.0, 1e-5);
}

TEST(Deskew, ImuGapAndMissingCoverageAreInputErrors) {
  Motion mo;
  auto imu = mo.imu_samples(0.0, 1.0, 200.0);
  const Eigen::Vector3d z = Eigen::Vector3d::Zero(), g(0, 0, -9.80665);
  // Gap: drop 0.3 .. 0.5 s.
  std::vector<sensors::ImuSample> gap;
  for (const auto& s : imu)
    if (s.t < 0.3 || s.t > 0.5) gap.push_back(s);
  try {
    imu_scan_motion(gap, 0.25, 0.35, z, g, z, z);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "imu");
    EXPECT_NE(std::string(e.what()).find("gap"), std::string::npos) << e.what();
  }
  EXPECT_THROW(imu_scan_motion(imu, 0.95, 1.05, z, g, z, z), InputError);  // beyond the last sample
  EXPECT_THROW(imu_scan_motion({}, 0.0, 0.1, z, g, z, z), InputError);
  auto bad = imu;
  bad[40].gyro.x() = std::nan("");
  EXPECT_THROW(imu_scan_motion(bad, 0.15, 0.25, z, g, z, z), InputError);
}

}  // namespace
}  // namespace georeg::odometry
