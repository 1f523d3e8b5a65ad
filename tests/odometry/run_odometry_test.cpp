#include "georeg/odometry/run_odometry.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "georeg/common/error.h"
#include "georeg/io/csv.h"
#include "georeg/io/ply.h"
#include "georeg/io/tum.h"
#include "georeg/odometry/drift.h"
#include "georeg/odometry/output.h"
#include "synthetic_world.h"

namespace fs = std::filesystem;

namespace georeg::odometry {
namespace {

struct SyntheticDataset {
  std::string dir;
  test::World world = test::street_world();
  test::Motion motion;
  Eigen::Isometry3d T_bl = test::test_T_body_lidar();
  std::vector<sensors::ImuSample> imu;
  sensors::Trajectory truth;  // body in "world" at the scan stamps
  std::size_t n = 30;

  explicit SyntheticDataset(const std::string& name) {
    dir = (fs::path(GEOREG_BINARY_DIR) / "test_odometry" / name).string();
    fs::remove_all(dir);
    motion.v0 = Eigen::Vector3d(2.5, 0.0, 0.0);
    motion.yaw_rate = 0.2;
    motion.hold_s = 0.75;  // at rest while the odom frame is levelled
    motion.ramp_s = 1.0;
    imu = motion.imu_samples(0.0, 4.0, 200.0);
    io::DatasetInfo info;
    info.crs = "EPSG:25832";
    info.origin = Eigen::Vector3d(356000.0, 5655000.0, 0.0);
    info.lidar.T_body_lidar = io::Extrinsic::from_isometry(T_bl);
    io::DatasetWriter w(dir, info);
    test::LidarSpec spec;
    spec.noise_sigma = 0.01;
    for (std::size_t k = 0; k < n; ++k) {
      const double t = 0.2 + 0.1 * k;
      w.append_scan(test::simulate_scan(world, [&](double x) { return motion.pose(x); }, T_bl, t, spec, k, k));
      const Eigen::Isometry3d T = motion.pose(t);
      truth.push_back({t, T.translation() + info.origin, Eigen::Quaterniond(T.linear())});
    }
    w.write_imu(imu);
    w.write_truth_scans(truth);
    w.close();
  }
  void rewrite_imu(const std::vector<sensors::ImuSample>& samples) const {
    std::ofstream f(fs::path(dir) / "imu.csv");
    f << "t,gx,gy,gz,ax,ay,az\n";
    f.precision(17);
    for (const auto& s : samples)
      f << s.t << ',' << s.gyro.x() << ',' << s.gyro.y() << ',' << s.gyro.z() << ',' << s.accel.x() << ','
        << s.accel.y() << ',' << s.accel.z() << '\n';
  }
};

RunOptions quiet() {
  RunOptions o;
  o.quiet = true;
  return o;
}

TEST(RunOdometry, WholeDatasetWithOutputsAndDrift) {
  SyntheticDataset d("whole");
  const io::Dataset ds = io::open_dataset(d.dir);
  const std::string out = d.dir + "_out";
  fs::remove_all(out);
  OdometryRunConfig cfg;
  cfg.local_maps.max_path_length_m = 2.0;  // several local maps in 4.6 m
  OdometryWriter writer(out);
  std::vector<LocalMap> maps;
  RunCallbacks cb;
  cb.on_scan = [&](const ScanOdometry& o) { writer.write_scan(o); };
  cb.on_local_map = [&](LocalMap&& m) {
    writer.write_local_map(m);
    maps.push_back(std::move(m));
  };
  const RunSummary s = run_odometry(ds, cfg, quiet(), cb);
  writer.close();
  EXPECT_EQ(s.scans, d.n);
  EXPECT_EQ(s.processed, d.n);
  EXPECT_EQ(s.mode, "lidar-inertial");
  EXPECT_EQ(s.scan_seconds.size(), d.n);
  EXPECT_GT(s.median_scan_ms, 0.0);
  double truth_path = 0.0;
  for (std::size_t i = 1; i < d.truth.size(); ++i) truth_path += (d.truth[i].p - d.truth[i - 1].p).norm();
  EXPECT_GT(truth_path, 4.0);
  EXPECT_NEAR(s.path_length_m, truth_path, 0.05 * truth_path);
  ASSERT_GE(maps.size(), 2u);
  EXPECT_EQ(s.local_maps, maps.size());
  for (std::size_t i = 0; i < maps.size(); ++i) {
    EXPECT_EQ(maps[i].id, i);
    EXPECT_FALSE(maps[i].surfels.dirty());
    EXPECT_GE(maps[i].t_ref, maps[i].t_begin);
    EXPECT_LE(maps[i].t_ref, maps[i].t_end);
    EXPECT_GT(maps[i].ground_points_odom.size(), 100u);
  }

  // odometry.tum: one pose per scan, full precision, and it drifts little against the truth.
  const sensors::Trajectory est = io::read_tum(out + "/odometry.tum");
  ASSERT_EQ(est.size(), d.n);
  ASSERT_EQ(writer.trajectory().size(), est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    EXPECT_EQ(est[i].t, writer.trajectory()[i].t);
    EXPECT_EQ(est[i].p, writer.trajectory()[i].p);  // bit-exact round trip
  }
  const DriftResult r = evaluate_drift(est, *ds.truth_scans, DriftConfig{{1.0, 2.0, 4.0}, 1, 1e-6});
  EXPECT_EQ(r.matched, d.n);
  EXPECT_LT(r.ate_rmse_pct, 0.5);
  EXPECT_LT(r.rpe_translation_pct, 1.0);

  // CSV files: as many rows as keyframes / local maps / scans.
  auto rows = [](const std::string& path) {
    io::CsvReader rd(path);
    std::size_t n = 0;
    while (rd.next()) ++n;
    return n;
  };
  EXPECT_EQ(rows(out + "/keyframes.csv"), s.keyframes);
  EXPECT_EQ(rows(out + "/local_maps.csv"), maps.size());
  EXPECT_EQ(rows(out + "/odometry_scans.csv"), d.n);
  io::CsvReader lm(out + "/local_maps.csv");
  ASSERT_TRUE(lm.next());
  EXPECT_DOUBLE_EQ(lm.get_double(lm.column("t_ref")), maps[0].t_ref);
  EXPECT_EQ(lm.get_int(lm.column("scans"), 0, 1000), static_cast<long long>(maps[0].scans.size()));
}

TEST(RunOdometry, MissingImuNamesTheFile) {
  SyntheticDataset d("no_imu");
  fs::remove(fs::path(d.dir) / "imu.csv");
  const io::Dataset ds = io::open_dataset(d.dir);
  try {
    run_odometry(ds, {}, quiet());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.source().find("imu.csv"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("--odometry-tum"), std::string::npos) << e.what();
  }
}

TEST(RunOdometry, ImuGapNamesTheFileAndTheScan) {
  SyntheticDataset d("imu_gap");
  std::vector<sensors::ImuSample> gap;
  for (const auto& s : d.imu)
    if (s.t < 1.0 || s.t > 1.3) gap.push_back(s);
  d.rewrite_imu(gap);
  const io::Dataset ds = io::open_dataset(d.dir);
  try {
    run_odometry(ds, {}, quiet());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.source().find("imu.csv"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("gap"), std::string::npos) << e.what();
    // Scan 7's sweep [0.9, 1.0) holds the sample at 0.995 s, whose successor comes 0.31 s later.
    EXPECT_NE(e.message().find("scan 7"), std::string::npos) << e.what();
  }
}

TEST(RunOdometry, NanPointsAndEmptyScansAreCountedSkips) {
  SyntheticDataset d("bad_scans");
  io::Dataset ds = io::open_dataset(d.dir);
  // Scan 15: a third of the points NaN; scan 19: only NaN points; scan 22: no points at all.
  sensors::PointCloud c5 = ds.load_scan(15).cloud;
  std::size_t nan = 0;
  for (std::size_t i = 0; i < c5.size(); i += 3, ++nan) c5.xyz[i].setConstant(std::nanf(""));
  io::write_scan_ply(ds.scan_path(15), c5);
  sensors::PointCloud c9 = ds.load_scan(19).cloud;
  for (auto& p : c9.xyz) p.setConstant(std::nanf(""));
  io::write_scan_ply(ds.scan_path(19), c9);
  io::write_scan_ply(ds.scan_path(22), sensors::PointCloud{});
  const RunSummary s = run_odometry(ds, {}, quiet());
  EXPECT_EQ(s.scans, d.n);
  EXPECT_EQ(s.skipped_empty, 2u);
  EXPECT_EQ(s.processed, d.n - 2);
  EXPECT_EQ(s.points_non_finite, nan + c9.size());
  EXPECT_EQ(s.registration_rejected, 0u);
}

TEST(RunOdometry, ExternalTumReplacesTheBuiltInOdometry) {
  SyntheticDataset d("external");
  const std::string tum = d.dir + "/external.tum";
  sensors::Trajectory odom;
  for (const auto& p : d.truth) odom.push_back({p.t, p.p - d.truth.front().p, p.q});
  io::write_tum(tum, odom);
  fs::remove(fs::path(d.dir) / "imu.csv");  // external odometry needs no IMU
  const io::Dataset ds = io::open_dataset(d.dir);
  RunOptions o = quiet();
  o.external_tum = tum;
  sensors::Trajectory got;
  RunCallbacks cb;
  cb.on_scan = [&](const ScanOdometry& s) {
    EXPECT_FALSE(s.imu.has_value());
    got.push_back({s.stamp, s.T_odom_body.translation(), Eigen::Quaterniond(s.T_odom_body.linear())});
  };
  const RunSummary s = run_odometry(ds, {}, o, cb);
  EXPECT_EQ(s.mode, "external " + tum);
  ASSERT_EQ(got.size(), d.n);
  for (std::size_t i = 0; i < d.n; ++i) EXPECT_LT((got[i].p - odom[i].p).norm(), 1e-9);
  EXPECT_GE(s.local_maps, 1u);
}

}  // namespace
}  // namespace georeg::odometry
