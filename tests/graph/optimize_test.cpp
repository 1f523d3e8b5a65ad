// The optimisation stage: odometry outputs read back as graph input (with the
// odometry module's own writer), GNSS to the map frame (PROJ, lever arm),
// refined rows to d_a, the two modes on a synthetic flight, bad input.
#include "common/temp_dir.h"
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "georeg/common/error.h"
#include "georeg/geo/converter.h"
#include "georeg/graph/gnss_input.h"
#include "georeg/graph/odometry_input.h"
#include "georeg/graph/optimize.h"
#include "georeg/io/tum.h"
#include "georeg/odometry/output.h"
#include "synthetic_flight.h"

namespace georeg::graph {
namespace {

namespace fs = std::filesystem;
using testing::FlightOptions;
using testing::make_flight;
using testing::position_rmse;

fs::path temp_dir(const std::string& name) {
  const fs::path d = georeg::testing::test_temp_dir() / name;
  fs::create_directories(d);
  return d;
}

Eigen::Isometry3d iso(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = t;
  return T;
}

/// Three scans written by odometry::OdometryWriter: the first without T_o.
fs::path write_odometry(const std::string& name) {
  const fs::path d = temp_dir(name);
  odometry::OdometryWriter w(d.string());
  for (int i = 0; i < 3; ++i) {
    odometry::ScanOdometry o;
    o.index = static_cast<std::size_t>(i);
    o.stamp = 10.0 + 0.1 * i;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()));
    o.T_odom_body = iso(q, Eigen::Vector3d(1.0 * i, 0.5 * i, 0.0));
    o.gyro_bias = Eigen::Vector3d(0.001 * (i + 1), 0.0, -0.002);
    if (i > 0) {
      o.has_T_o = true;
      o.ref_stamp = 10.0;
      o.T_o = iso(q, Eigen::Vector3d(1.0 * i, 0.5 * i, 0.0));
      o.cov_T_o = surfel::Matrix6d::Identity() * 1e-4 * (i + 1);
      o.cov_T_o(0, 1) = o.cov_T_o(1, 0) = 2e-5;
    }
    w.write_scan(o);
  }
  w.close();
  return d;
}

TEST(OdometryInputTest, ReadsWhatTheOdometryWrites) {
  const fs::path d = write_odometry("roundtrip");
  const auto rows = read_odometry_scans((d / "odometry_scans.csv").string());
  const auto traj = io::read_tum((d / "odometry.tum").string());
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_FALSE(rows[0].has_T_o);
  ASSERT_TRUE(rows[2].has_T_o);
  EXPECT_DOUBLE_EQ(rows[2].ref_stamp, 10.0);
  EXPECT_NEAR(rows[2].T_o.t.x(), 2.0, 1e-12);
  EXPECT_NEAR(rows[2].covariance(0, 0), 3e-4, 1e-15);
  EXPECT_NEAR(rows[2].covariance(1, 0), 2e-5, 1e-15);  // upper triangle mirrored
  EXPECT_NEAR(geometry::yaw_of(rows[2].T_o.q), 0.2, 1e-12);

  // IMU at 200 Hz over the scans: two e_Delta windows, biases = mean of the rows.
  std::vector<sensors::ImuSample> imu;
  for (int k = 0; k <= 60; ++k) {
    sensors::ImuSample s;
    s.t = 9.95 + 0.005 * k;
    s.accel = Eigen::Vector3d(0, 0, 9.80665);
    imu.push_back(s);
  }
  GraphInput in;
  const OdometryInputStats st = odometry_to_graph_input(traj, rows, imu, sensors::ImuNoise{}, {}, in);
  EXPECT_EQ(st.scans, 3u);
  EXPECT_EQ(st.odometry, 2u);
  EXPECT_EQ(st.imu, 2u);
  ASSERT_EQ(in.odometry.size(), 2u);
  EXPECT_DOUBLE_EQ(in.odometry[1].t_to, traj[2].t);
  EXPECT_NEAR(in.gyro_bias0.x(), 0.002, 1e-12);
  EXPECT_NEAR(in.imu[1].preintegration.dt(), 0.1, 1e-9);

  // A gap in the IMU drops that window with a warning, not an error.
  imu.erase(imu.begin() + 35, imu.begin() + 50);
  GraphInput in2;
  const OdometryInputStats st2 = odometry_to_graph_input(traj, rows, imu, sensors::ImuNoise{}, {}, in2);
  EXPECT_EQ(st2.imu, 1u);
  EXPECT_EQ(st2.imu_skipped, 1u);
  EXPECT_FALSE(st2.warnings.empty());
}

TEST(OdometryInputTest, BadRowsNameFileLineAndColumn) {
  const fs::path d = write_odometry("bad");
  const std::string path = (d / "odometry_scans.csv").string();
  std::ifstream in(path);
  std::string header, r0, r1, r2;
  std::getline(in, header);
  std::getline(in, r0);
  std::getline(in, r1);
  std::getline(in, r2);
  in.close();
  // Negative variance cov_00 on the second data row (line 3).
  const std::string cov_col = "cov_00";
  std::size_t col = 0;
  {
    std::istringstream h(header);
    std::string name;
    while (std::getline(h, name, ',') && name != cov_col) ++col;
  }
  std::vector<std::string> f;
  {
    std::istringstream s(r1);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
  }
  f[col] = "-1";
  std::string bad;
  for (std::size_t i = 0; i < f.size(); ++i) bad += (i ? "," : "") + f[i];
  std::ofstream(path) << header << "\n" << r0 << "\n" << bad << "\n" << r2 << "\n";
  try {
    read_odometry_scans(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(e.where().find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("positive semi-definite"), std::string::npos) << e.what();
  }
  // Rows that do not match odometry.tum.
  const auto traj = io::read_tum((d / "odometry.tum").string());
  std::vector<OdometryScanRow> rows(2);
  GraphInput gi;
  EXPECT_THROW(odometry_to_graph_input(traj, rows, {}, {}, {}, gi), InputError);
}

TEST(GnssInputTest, ToMapFrameWithLeverArm) {
  io::Dataset ds;
  ds.info.crs = "EPSG:25832";
  ds.info.origin = Eigen::Vector3d(364400.0, 5621100.0, 0.0);
  ds.info.gnss.lever_arm_m = Eigen::Vector3d(0.0, 0.0, 0.25);
  const geo::GeoConverter conv(ds.info.crs);
  const Eigen::Vector3d body_map(123.0, -45.0, 80.0);
  // Body pitched by 0.3 rad: the antenna 0.25 m up the body z axis.
  const Eigen::Quaterniond q_enu_body(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  for (int i = 0; i < 3; ++i) {
    sensors::AttitudeSample a;
    a.t = 1.0 * i;
    a.q_enu_body = q_enu_body;
    ds.attitude.push_back(a);
  }
  const Eigen::Vector3d world0 = ds.info.origin + body_map;
  const geo::Geodetic g0 = conv.to_geodetic(world0);
  const Eigen::Matrix3d R_map_enu =
      Eigen::AngleAxisd(conv.meridian_convergence(g0.lat_deg, g0.lon_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d antenna_world = world0 + R_map_enu * (q_enu_body * ds.info.gnss.lever_arm_m);
  const geo::Geodetic g = conv.to_geodetic(antenna_world);
  sensors::GnssFix f;
  f.t = 0.5;
  f.lat_deg = g.lat_deg;
  f.lon_deg = g.lon_deg;
  f.alt_m = g.h_m;
  f.cov_m2 = Eigen::Vector3d(4.0, 1.0, 9.0);
  ds.gnss.push_back(f);
  sensors::GnssFix nofix = f;
  nofix.t = 0.7;
  nofix.status = sensors::GnssStatus::kNoFix;
  ds.gnss.push_back(nofix);
  f.t = 5.0;  // beyond the attitude: lever arm with a level body, counted
  ds.gnss.push_back(f);

  GnssInputStats st;
  const auto out = gnss_to_map(ds, {}, &st);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(st.no_fix, 1u);
  EXPECT_EQ(st.level_lever_arm, 1u);
  EXPECT_LT((out[0].p_map - body_map).norm(), 2e-3) << out[0].p_map.transpose();
  // Level body: the lever arm removed straight down, off by the pitch's horizontal shift.
  EXPECT_NEAR((out[1].p_map - body_map).head<2>().norm(), 0.25 * std::sin(0.3), 2e-3);
  // Covariance rotated by the meridian convergence: trace kept, east/north mixed.
  EXPECT_NEAR(out[0].covariance.trace(), 14.0, 1e-9);
  EXPECT_NEAR(out[0].covariance(2, 2), 9.0, 1e-12);
}

TEST(RefinedToGraphTest, AcceptedRowsInTheMapFrame) {
  std::vector<io::RefinedGnssRow> rows(3);
  const Eigen::Vector3d origin(1000.0, 2000.0, 10.0);
  for (int i = 0; i < 3; ++i) {
    rows[i].t = i;
    rows[i].accepted = i != 1;
    rows[i].p_world = origin + Eigen::Vector3d(i, 2.0 * i, 3.0);
    rows[i].q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  }
  rows[1].p_world.setConstant(std::numeric_limits<double>::quiet_NaN());
  OptimizeConfig c;
  c.refined_sigma_m = 0.1;
  const auto a = refined_to_graph(rows, origin, c);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].local_map, 2u);
  EXPECT_NEAR((a[1].T_map_body.t - Eigen::Vector3d(2.0, 4.0, 3.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(a[0].information(0, 0), 100.0, 1e-9);
}

/// A 20 s synthetic flight, split into the stage's inputs.
struct StageFlight {
  testing::Flight f;
  GraphInput base;
  std::vector<AbsolutePoseInput> refined;
};
StageFlight stage_flight(double outlier_share = 0.0) {
  FlightOptions o;
  o.duration_s = 20.0;
  o.gnss_rate_hz = 5.0;
  o.refined_period_s = 4.0;
  o.outlier_share = outlier_share;
  StageFlight s{make_flight(o), {}, {}};
  s.base = s.f.input;
  s.refined = s.base.refined;
  s.base.refined.clear();
  return s;
}

double gnss_rmse(const testing::Flight& f) {
  double raw = 0.0;
  for (const auto& g : f.input.gnss) raw += (g.p_map - f.truth.position(g.t)).squaredNorm();
  return std::sqrt(raw / static_cast<double>(f.input.gnss.size()));
}

TEST(OptimizeTest, BothModesAndTheirOutputs) {
  const StageFlight s = stage_flight();
  OptimizeConfig config;
  config.graph.refined.min_sigma_m = 0.03;  // the synthetic refined poses' own noise (default: a model's 0.1 m)
  const OptimizeRun run = optimize(s.base, s.refined, config);
  ASSERT_TRUE(run.raw && run.refined);
  EXPECT_EQ(run.raw->stats[static_cast<int>(ResidualType::kAbsolutePose)].count, 0u);
  EXPECT_EQ(run.refined->stats[static_cast<int>(ResidualType::kAbsolutePose)].count, s.refined.size());
  EXPECT_EQ(run.refined->anchor_init.source, AnchorSource::kRefined);
  const double raw_gnss = gnss_rmse(s.f);
  const double e_raw = position_rmse(s.f.truth, run.raw->trajectory);
  const double e_ref = position_rmse(s.f.truth, run.refined->trajectory);
  EXPECT_LT(e_raw, raw_gnss);
  EXPECT_LT(e_ref, 0.05);  // refined poses at 3 cm: the refined mode follows them
  EXPECT_LT(e_ref, e_raw);

  const fs::path d = temp_dir("outputs");
  OptimizeRun w = run;
  w.origin = Eigen::Vector3d(364400.0, 5621100.0, 0.0);
  write_optimize_outputs(w, d.string());
  const auto t_ref = io::read_tum((d / "trajectory.tum").string());
  const auto t_raw = io::read_tum((d / "trajectory_raw_gnss.tum").string());
  ASSERT_EQ(t_ref.size(), s.base.scans.size());
  ASSERT_EQ(t_raw.size(), s.base.scans.size());
  EXPECT_NEAR((t_ref[5].p - w.origin - run.refined->trajectory[5].p).norm(), 0.0, 1e-6);
  std::ifstream js(d / "optimize_summary.json");
  const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"trajectory_tum\": \"refined\""), std::string::npos);
  EXPECT_NE(text.find("\"absolute_pose\""), std::string::npos);
  EXPECT_NE(text.find("\"gnss_rejected\""), std::string::npos);
}

TEST(OptimizeTest, ParallelModesGiveTheSequentialResults) {
  const StageFlight s = stage_flight();
  OptimizeConfig sequential;
  sequential.parallel_modes = false;
  const OptimizeRun a = optimize(s.base, s.refined, OptimizeConfig{});
  const OptimizeRun b = optimize(s.base, s.refined, sequential);
  ASSERT_TRUE(a.raw && a.refined && b.raw && b.refined);
  ASSERT_EQ(a.raw->trajectory.size(), b.raw->trajectory.size());
  ASSERT_EQ(a.refined->trajectory.size(), b.refined->trajectory.size());
  double d_raw = 0.0, d_ref = 0.0;
  for (std::size_t i = 0; i < a.raw->trajectory.size(); ++i) {
    d_raw = std::max(d_raw, (a.raw->trajectory[i].p - b.raw->trajectory[i].p).norm());
    d_ref = std::max(d_ref, (a.refined->trajectory[i].p - b.refined->trajectory[i].p).norm());
  }
  EXPECT_LT(d_raw, 1e-6);
  EXPECT_LT(d_ref, 1e-6);
  EXPECT_GT(position_rmse(s.f.truth, a.raw->trajectory), position_rmse(s.f.truth, a.refined->trajectory));
}

TEST(OptimizeTest, RawModeRejectsGrossOutliersAndReportsThem) {
  const StageFlight s = stage_flight(0.2);
  std::size_t outliers = 0;
  for (bool b : s.f.gnss_outlier) outliers += b ? 1 : 0;
  ASSERT_GT(outliers, 5u);
  const OptimizeRun run = optimize(s.base, {}, OptimizeConfig{});
  ASSERT_TRUE(run.raw);
  EXPECT_FALSE(run.refined);
  EXPECT_EQ(run.raw->gnss_rejected, outliers);
  EXPECT_LT(position_rmse(s.f.truth, run.raw->trajectory), 0.5);
  bool warned = false;
  for (const auto& w : run.warnings) warned |= w.find("raw-GNSS-only") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(OptimizeTest, NoAbsoluteInformationIsAnInputError) {
  StageFlight s = stage_flight();
  s.base.gnss.clear();
  EXPECT_THROW(optimize(s.base, {}, OptimizeConfig{}), InputError);
  // Refined poses only: the raw mode is skipped with a warning, the refined one runs.
  const OptimizeRun run = optimize(s.base, s.refined, OptimizeConfig{});
  EXPECT_FALSE(run.raw);
  ASSERT_TRUE(run.refined);
  EXPECT_FALSE(run.warnings.empty());
}

}  // namespace
}  // namespace georeg::graph
