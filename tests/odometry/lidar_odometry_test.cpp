#include "georeg/odometry/lidar_odometry.h"
#include "georeg/odometry/deskew.h"
#include "georeg/odometry/voxel_grid.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "georeg/common/error.h"
#include "synthetic_world.h"

namespace georeg::odometry {
namespace {

// The defaults with keyframes every metre / 5 deg: the test flights are a few
// metres long and must cross several keyframes (the default is 5 m / 30 deg).
// A named config (GCC 12 -O3 warns spuriously about a temporary's vector).
const OdometryConfig& short_flight_config() {
  static const OdometryConfig c = [] {
    OdometryConfig o;
    o.keyframes.min_translation_m = 1.0;
    o.keyframes.min_rotation_deg = 5.0;
    return o;
  }();
  return c;
}

struct Flight {
  test::World world = test::street_world();
  test::Motion motion;
  Eigen::Isometry3d T_bl = test::test_T_body_lidar();
  test::LidarSpec spec;
  std::vector<sensors::ImuSample> imu;
  double t_first = 0.2;

  Flight() {
    motion.v0 = Eigen::Vector3d(2.5, 0.0, 0.0);
    motion.yaw_rate = 0.25;  // 14 deg/s
    motion.yaw0 = -0.3;
    motion.tilt = Eigen::Quaterniond(Eigen::AngleAxisd(0.06, Eigen::Vector3d(0.2, 1.0, 0.0).normalized()));
    // At rest while the odom frame is levelled (first scan + 0.5 s), then off.
    motion.hold_s = 0.75;
    motion.ramp_s = 1.0;
    spec.noise_sigma = 0.01;
    imu = motion.imu_samples(0.0, 6.0, 200.0);
  }
  sensors::Scan scan(std::size_t k) const {
    return test::simulate_scan(world, [&](double t) { return motion.pose(t); }, T_bl, t_first + 0.1 * k, spec,
                               100 + k, k);
  }
};

// Relative motion from the first scan, which is what the odom frame shows up
// to its (arbitrary) yaw: T_0⁻¹ T_k.
Eigen::Isometry3d relative(const Eigen::Isometry3d& T0, const Eigen::Isometry3d& Tk) { return T0.inverse() * Tk; }

TEST(LidarOdometry, FollowsASyntheticFlight) {
  Flight f;
  LidarOdometry odo(short_flight_config(), f.T_bl, f.imu);
  const std::size_t n = 30;
  Eigen::Isometry3d T_est0 = Eigen::Isometry3d::Identity();
  double max_err = 0.0, max_rot = 0.0;
  std::size_t keyframes = 0, with_T_o = 0;
  // Keyframes the thresholds give on the TRUE motion (at rest, speeding up, then 2.5 m/s).
  std::size_t keyframes_true = 1;
  Eigen::Isometry3d T_kf_true = f.motion.pose(f.t_first);
  for (std::size_t k = 1; k < n; ++k) {
    const Eigen::Isometry3d T = f.motion.pose(f.t_first + 0.1 * static_cast<double>(k));
    if (is_new_keyframe(T_kf_true, T, short_flight_config().keyframes)) {
      ++keyframes_true;
      T_kf_true = T;
    }
  }
  ASSERT_GE(keyframes_true, 4u);  // the flight does cross the thresholds
  for (std::size_t k = 0; k < n; ++k) {
    const ProcessedScan ps = odo.process(f.scan(k));
    ASSERT_FALSE(ps.skipped) << ps.skip_reason;
    const ScanOdometry& o = ps.odom;
    EXPECT_EQ(o.index, k);
    if (k == 0) {
      T_est0 = o.T_odom_body;
      // Odom origin at the first body position; gravity aligned (roll/pitch of the truth).
      EXPECT_LT(o.T_odom_body.translation().norm(), 1e-12);
      const Eigen::Vector3d up_true = f.motion.q(f.t_first).conjugate() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d up_est = Eigen::Quaterniond(o.T_odom_body.linear()).conjugate() * Eigen::Vector3d::UnitZ();
      EXPECT_LT((up_true - up_est).norm(), 1e-3);
      EXPECT_FALSE(o.has_T_o);
      EXPECT_FALSE(o.imu.has_value());
    } else {
      EXPECT_TRUE(o.registered) << "scan " << k;
      EXPECT_TRUE(o.has_T_o);
      ASSERT_TRUE(o.imu.has_value());
      EXPECT_NEAR(o.imu->dt(), 0.1, 1e-9);
      EXPECT_NEAR(o.imu_t0, f.t_first + 0.1 * (k - 1), 1e-9);
      ++with_T_o;
    }
    keyframes += o.keyframe ? 1 : 0;
    const Eigen::Isometry3d rel_true = relative(f.motion.pose(f.t_first), f.motion.pose(o.stamp));
    const Eigen::Isometry3d rel_est = relative(T_est0, o.T_odom_body);
    max_err = std::max(max_err, (rel_true.translation() - rel_est.translation()).norm());
    if (std::getenv("GEOREG_ODOM_DEBUG"))
      std::printf("k=%zu err=%.4f true=(%.3f %.3f %.3f) est=(%.3f %.3f %.3f) corr=%.3f m %.3f deg assoc=%zu it=%d reg=%zu kf=%d v=(%.2f %.2f %.2f)\n", k,
                  (rel_true.translation() - rel_est.translation()).norm(), rel_true.translation().x(),
                  rel_true.translation().y(), rel_true.translation().z(), rel_est.translation().x(),
                  rel_est.translation().y(), rel_est.translation().z(), o.correction_m, o.correction_deg,
                  o.associations, o.iterations, o.points_registered, o.keyframe ? 1 : 0, o.v_odom.x(), o.v_odom.y(), o.v_odom.z());
    max_rot = std::max(max_rot, Eigen::AngleAxisd(rel_true.linear().transpose() * rel_est.linear()).angle());
    // Velocity estimate in the odom frame.
    if (k >= 5) {
      const Eigen::Vector3d v_true = T_est0.linear() * (f.motion.q(f.t_first).conjugate() * f.motion.v(o.stamp));
      EXPECT_LT((o.v_odom - v_true).norm(), 0.1) << "scan " << k;
    }
  }
  // ~4.6 m flown: error of a few cm, rotation < 0.2 deg.
  EXPECT_LT(max_err, 0.035);
  EXPECT_LT(max_rot * 180.0 / M_PI, 0.2);
  // The same keyframe decisions as on the true motion, up to one near a threshold.
  EXPECT_GE(keyframes + 1, keyframes_true);
  EXPECT_LE(keyframes, keyframes_true + 1);
  EXPECT_EQ(with_T_o, n - 1);
}

TEST(LidarOdometry, RelativePoseToThePreviousKeyframeAndItsCovariance) {
  Flight f;
  LidarOdometry odo(short_flight_config(), f.T_bl, f.imu);
  std::vector<ScanOdometry> out;
  for (std::size_t k = 0; k < 12; ++k) out.push_back(odo.process(f.scan(k)).odom);
  for (std::size_t k = 1; k < out.size(); ++k) {
    const ScanOdometry& o = out[k];
    // The previous keyframe is the last keyframe strictly before this scan.
    std::size_t ref = 0;
    for (std::size_t j = 0; j < k; ++j)
      if (out[j].keyframe) ref = j;
    EXPECT_EQ(o.ref_scan_index, out[ref].index);
    EXPECT_EQ(o.ref_keyframe_id, out[ref].keyframe_id);
    EXPECT_DOUBLE_EQ(o.ref_stamp, out[ref].stamp);
    const Eigen::Isometry3d T_o = out[ref].T_odom_body.inverse() * o.T_odom_body;
    EXPECT_LT((T_o.matrix() - o.T_o.matrix()).norm(), 1e-9);
    // Covariance: symmetric positive definite, sub-decimetre in a well-constrained street.
    Eigen::SelfAdjointEigenSolver<surfel::Matrix6d> es(o.cov_T_o);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
    EXPECT_LT(std::sqrt(o.cov_T_o.diagonal().head<3>().maxCoeff()), 0.1);
  }
}

TEST(LidarOdometry, CleanUpCountsNonFinitePointsAndSkipsEmptyScans) {
  Flight f;
  LidarOdometry odo(short_flight_config(), f.T_bl, f.imu);
  ProcessedScan first;
  for (std::size_t k = 0; k < 10; ++k) {
    ProcessedScan p = odo.process(f.scan(k));
    if (k == 0) first = std::move(p);
  }
  sensors::Scan s0 = f.scan(10);
  const std::size_t n0 = s0.cloud.size();
  for (std::size_t i = 0; i < n0; i += 10) s0.cloud.xyz[i].x() = std::nanf("");
  const ProcessedScan p0 = odo.process(std::move(s0));
  ASSERT_FALSE(p0.skipped);
  EXPECT_TRUE(p0.odom.registered);
  EXPECT_EQ(p0.odom.points_raw, n0);
  EXPECT_EQ(p0.odom.points_non_finite, (n0 + 9) / 10);
  EXPECT_EQ(p0.points_body.size(), n0 - p0.odom.points_non_finite - p0.odom.points_cropped);
  for (const auto& p : p0.points_body.xyz) EXPECT_TRUE(p.allFinite());

  // A scan whose points are all NaN is skipped, and the next one still registers.
  sensors::Scan s1 = f.scan(11);
  for (auto& p : s1.cloud.xyz) p.setConstant(std::nanf(""));
  const ProcessedScan p1 = odo.process(std::move(s1));
  EXPECT_TRUE(p1.skipped);
  EXPECT_EQ(p1.reason, SkipReason::kEmpty);
  sensors::Scan empty;
  empty.index = 12;
  empty.stamp = f.t_first + 1.2;
  EXPECT_TRUE(odo.process(empty).skipped);
  const ProcessedScan p3 = odo.process(f.scan(13));
  ASSERT_FALSE(p3.skipped);
  EXPECT_TRUE(p3.odom.registered);
  EXPECT_NEAR(p3.odom.imu->dt(), 0.3, 1e-9);  // preintegrated from the last processed scan
  const Eigen::Isometry3d rel_true = f.motion.pose(f.t_first).inverse() * f.motion.pose(p3.odom.stamp);
  const Eigen::Isometry3d rel_est = first.odom.T_odom_body.inverse() * p3.odom.T_odom_body;
  EXPECT_LT((rel_true.translation() - rel_est.translation()).norm(), 0.03);
}

TEST(LidarOdometry, TimeGoingBackwardsIsAnInputError) {
  Flight f;
  LidarOdometry odo(short_flight_config(), f.T_bl, f.imu);
  odo.process(f.scan(3));
  try {
    odo.process(f.scan(2));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "scan 2");
    EXPECT_EQ(e.where(), InputError::field("stamp"));
    EXPECT_NE(e.message().find("backwards"), std::string::npos);
  }
  EXPECT_THROW(odo.process(f.scan(3)), InputError);  // a repeated stamp too
}

TEST(LidarOdometry, MissingImuGapsAndScansOutsideTheImuSpan) {
  Flight f;
  const std::vector<sensors::ImuSample> none;
  LidarOdometry no_imu(short_flight_config(), f.T_bl, none);
  EXPECT_THROW(no_imu.process(f.scan(0)), InputError);

  // IMU only from 0.5 s: the earlier scans are skipped (counted by the caller), later ones work.
  std::vector<sensors::ImuSample> late;
  for (const auto& s : f.imu)
    if (s.t >= 0.5) late.push_back(s);
  LidarOdometry odo(short_flight_config(), f.T_bl, late);
  const ProcessedScan p0 = odo.process(f.scan(0));
  EXPECT_TRUE(p0.skipped);
  EXPECT_EQ(p0.reason, SkipReason::kOutsideImu);
  EXPECT_FALSE(odo.process(f.scan(4)).skipped);

  // A gap of 0.2 s inside the flight: InputError naming the IMU and the gap.
  std::vector<sensors::ImuSample> gap;
  for (const auto& s : f.imu)
    if (s.t < 0.62 || s.t > 0.82) gap.push_back(s);
  LidarOdometry odo2(short_flight_config(), f.T_bl, gap);
  odo2.process(f.scan(3));  // t = 0.5
  try {
    odo2.process(f.scan(4));  // t = 0.6 .. 0.7 crosses the gap
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "imu");
    EXPECT_NE(e.message().find("gap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace georeg::odometry
