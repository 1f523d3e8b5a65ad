// Ouster metadata, beam model and the simulated scan.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>

#include "georeg/common/error.h"
#include "georeg/io/ouster_metadata.h"
#include "georeg/io/ouster_scan.h"
#include "georeg/sim/lidar_model.h"
#include "georeg/sim/world.h"
#include "sim/sim_test_util.h"

namespace georeg::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

LidarConfig ideal() {
  LidarConfig c;
  c.range_noise_sigma_m = 0.0;
  c.dropout_probability = 0.0;
  c.grazing_cos_min = 0.0;
  c.label_confusion_rate = 0.0;
  c.dark_range_factor = 1.0;
  c.min_range_m = 0.1;
  return c;
}

/// A moving, turning sensor: 8 m/s along x, 90°/s yaw, slight roll.
Eigen::Isometry3d moving_pose(double t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.5 * std::numbers::pi * t, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(-2.0 + 8.0 * t, 0.5, 2.0);
  return T;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string p = std::string(GEOREG_BINARY_DIR) + "/" + name;
  std::ofstream(p) << text;
  return p;
}

TEST(OusterMetadata, LoadsTheRealOs0Table) {
  const OusterBeams b = load_ouster_metadata(test::ouster_json());
  ASSERT_EQ(b.rings(), 128);
  ASSERT_EQ(b.azimuth_deg.size(), 128u);
  EXPECT_DOUBLE_EQ(b.altitude_deg.front(), 45.75);
  EXPECT_DOUBLE_EQ(b.altitude_deg.back(), -46.26);
  EXPECT_DOUBLE_EQ(b.azimuth_deg.front(), 11.24);
  EXPECT_DOUBLE_EQ(b.lidar_origin_to_beam_origin_mm, 27.67);
  EXPECT_EQ(b.columns, 1024);
  EXPECT_DOUBLE_EQ(b.rate_hz, 10.0);
  EXPECT_EQ(b.product, "OS-0-128");
  EXPECT_NEAR(b.lidar_to_sensor.translation().z(), 0.03618, 1e-12);
  EXPECT_NEAR(b.lidar_to_sensor.linear()(0, 0), -1.0, 1e-12);
  EXPECT_NEAR(b.lidar_to_sensor.linear()(1, 1), -1.0, 1e-12);
}

TEST(OusterMetadata, BadFilesNameTheProblem) {
  EXPECT_THROW(load_ouster_metadata("/nonexistent/meta.json"), InputError);
  try {
    load_ouster_metadata(write_temp("bad_syntax.json", "{\"beam_altitude_angles\": [1, 2,"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("byte"), std::string::npos) << e.what();
  }
  try {
    load_ouster_metadata(write_temp("short_az.json",
                                    "{\"beam_altitude_angles\": [1, 2], \"beam_azimuth_angles\": [1],"
                                    "\"lidar_origin_to_beam_origin_mm\": 1, \"lidar_to_sensor_transform\": "
                                    "[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("beam_azimuth_angles"), std::string::npos) << e.what();
  }
  try {
    load_ouster_metadata(write_temp("no_origin.json", "{\"beam_altitude_angles\": [1], \"beam_azimuth_angles\": [1]}"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lidar_origin_to_beam_origin_mm"), std::string::npos) << e.what();
  }
}

TEST(OusterBeamModel, FollowsTheDocumentedFormula) {
  const OusterBeams b = load_ouster_metadata(test::ouster_json());
  // θ_e = 2π(1 − j/W) decreases with the column j (clockwise seen from above):
  // column 0 looks along +x of the lidar frame, column W/4 along −y.
  const Eigen::Vector3d d0 = beam_direction(b, 256, 63);  // θ_e = 3π/2
  const double az = std::atan2(d0.y(), d0.x());
  EXPECT_NEAR(az, -0.5 * std::numbers::pi - b.azimuth_deg[63] * kDeg, 1e-9);
  EXPECT_NEAR(std::asin(d0.z()), b.altitude_deg[63] * kDeg, 1e-9);
  // ouster_xyz: (r − n) along the beam from the beam origin n·(cos θ_e, sin θ_e, 0).
  const double n = b.lidar_origin_to_beam_origin_mm * 1e-3;
  const Eigen::Vector3d p = ouster_xyz(b, 100, 5, 10.0);
  const Eigen::Vector3d o = beam_origin(b, 100);
  EXPECT_NEAR(o.norm(), n, 1e-12);
  EXPECT_NEAR((p - o).norm(), 10.0 - n, 1e-9);
  EXPECT_NEAR((p - o).normalized().dot(beam_direction(b, 100, 5)), 1.0, 1e-12);
}

TEST(OusterBeamModel, TheSimulatorsBeamsAreTheCaptureDecodersBeams) {
  // What the simulator casts (sim::ouster_xyz, lidar frame, then
  // lidar_to_sensor) and what a real capture decodes to (io's XYZ table,
  // sensor frame) must be one model, or simulated and real scans differ.
  const OusterBeams b = load_ouster_metadata(test::ouster_json());
  const io::OusterMetadata meta = io::read_ouster_metadata(test::ouster_json());
  const io::OusterXyzTable table = io::make_ouster_xyz_table(meta);
  ASSERT_EQ(table.rows, b.rings());
  ASSERT_EQ(table.cols, b.columns);
  double worst = 0.0;
  for (int u = 0; u < table.rows; u += 7)
    for (int m = 0; m < table.cols; m += 13)
      for (const double r : {0.5, 7.25, 80.0}) {
        const std::size_t k = std::size_t(u) * std::size_t(table.cols) + std::size_t(m);
        const Eigen::Vector3d decoded = r * table.direction[k] + table.offset_m[k];
        worst = std::max(worst, (b.lidar_to_sensor * ouster_xyz(b, m, u, r) - decoded).norm());
      }
  EXPECT_LT(worst, 1e-9);
}

/// Every point's direction, reconstructed from the point and its column/ring, is the table's.
void check_directions(int columns) {
  const OusterBeams b = load_ouster_metadata(test::ouster_json());
  const World w = test::room(12.0, 9.0, 6.0);
  const RayCaster rc(w);
  LidarConfig cfg = ideal();
  cfg.columns = columns;
  ScanStats st;
  const double stamp = 100.0;
  const auto pose = [&](double t) { return moving_pose(t - stamp); };
  const sensors::PointCloud cloud = simulate_scan(rc, b, cfg, stamp, pose, 1, &st);
  ASSERT_EQ(st.rays, static_cast<std::size_t>(columns) * 128);
  ASSERT_EQ(cloud.size(), st.rays) << "a closed room returns every ray";
  cloud.check_consistent();
  OusterBeams bc = b;
  bc.columns = columns;
  const Eigen::Isometry3d sensor_to_lidar = b.lidar_to_sensor.inverse();
  double worst = 0.0, worst_surface = 0.0;
  std::set<float> times;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double t = cloud.time_s[i];
    ASSERT_GE(t, 0.0);
    ASSERT_LT(t, 0.1);
    times.insert(cloud.time_s[i]);
    const int col = column_of_time(b, cfg, t);
    const int ring = cloud.ring[i];
    const Eigen::Vector3d p_lidar = sensor_to_lidar * cloud.xyz[i].cast<double>();
    const Eigen::Vector3d dir = (p_lidar - beam_origin(bc, col)).normalized();
    worst = std::max(worst, std::acos(std::clamp(dir.dot(beam_direction(bc, col, ring)), -1.0, 1.0)) / kDeg);
    // The point lies on a room surface once placed with its own column's pose (motion distortion).
    const Eigen::Vector3d p_map = pose(stamp + t) * cloud.xyz[i].cast<double>();
    worst_surface = std::max(worst_surface, test::room_residual(p_map, 12.0, 9.0, 6.0));
  }
  EXPECT_LT(worst, 0.01) << "degrees";
  EXPECT_LT(worst_surface, 2e-3) << "m";
  EXPECT_EQ(times.size(), static_cast<std::size_t>(columns));
}

TEST(SimulateScan, RayDirectionsMatchTheBeamTable1024) { check_directions(1024); }
TEST(SimulateScan, RayDirectionsMatchTheBeamTable512) { check_directions(512); }

TEST(SimulateScan, RangeNoiseHasTheConfiguredSigma) {
  const OusterBeams b = load_ouster_metadata(test::ouster_json());
  const World w = test::room(12.0, 9.0, 6.0);
  const RayCaster rc(w);
  LidarConfig cfg = ideal();
  cfg.columns = 512;
  cfg.range_noise_sigma_m = 0.02;
  cfg.sensor_frame = false;
  const auto pose = [](double) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(1, -1, 2);
    return T;
  };
  const sensors::PointCloud cloud = simulate_scan(rc, b, cfg, 0.0, pose, 7, nullptr);
  double s2 = 0.0, mean = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d p = pose(0) * cloud.xyz[i].cast<double>();
    // Only wall points far from the corners: residual = |x| − 12 measured along x.
    if (std::abs(p.y()) > 7.0 || p.z() < 0.5 || p.z() > 5.5 || std::abs(p.x()) < 11.0) continue;
    const int col = column_of_time(b, cfg, cloud.time_s[i]);
    OusterBeams bc = b;
    bc.columns = 512;
    const Eigen::Vector3d d = beam_direction(bc, col, cloud.ring[i]);
    const double along = (std::abs(p.x()) - 12.0) / std::abs(d.x());  // range error along the beam
    mean += along;
    s2 += along * along;
    ++n;
  }
  ASSERT_GT(n, 5000u);
  mean /= static_cast<double>(n);
  const double sd = std::sqrt(s2 / static_cast<double>(n) - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(sd, 0.02, 0.002);
}

TEST(SimulateScan, SameSeedSameScanRegardlessOfThreads) {
  const OusterBeams b = load_ouster_metadata(test::ouster_json());
  const World w = test::room(12.0, 9.0, 6.0);
  const RayCaster rc(w);
  LidarConfig cfg;  // noise, drop-outs and confusion on
  cfg.columns = 512;
  cfg.label_confusion_rate = 0.2;
  cfg.dropout_probability = 0.1;
  const auto pose = [](double t) { return moving_pose(t); };
  sensors::PointCloud a, c;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = simulate_scan(rc, b, cfg, 0.0, pose, 42, nullptr);
  }
  const sensors::PointCloud b2 = simulate_scan(rc, b, cfg, 0.0, pose, 42, nullptr);
  ASSERT_EQ(a.size(), b2.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.xyz[i], b2.xyz[i]) << i;
    ASSERT_EQ(a.label[i], b2.label[i]);
    ASSERT_EQ(a.intensity[i], b2.intensity[i]);
    ASSERT_EQ(a.ring[i], b2.ring[i]);
  }
  c = simulate_scan(rc, b, cfg, 0.0, pose, 43, nullptr);
  std::size_t differ = a.size() != c.size() ? 1 : 0;
  for (std::size_t i = 0; i < std::min(a.size(), c.size()); ++i) differ += a.xyz[i] != c.xyz[i];
  EXPECT_GT(differ, a.size() / 2);
}

TEST(SimulateScan, DropoutsConfusionAndRangeLimits) {
  const OusterBeams b = load_ouster_metadata(test::ouster_json());
  const World w = test::room(12.0, 9.0, 6.0);
  const RayCaster rc(w);
  const auto pose = [](double) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0, 0, 2);
    return T;
  };
  LidarConfig cfg = ideal();
  cfg.columns = 512;
  cfg.dropout_probability = 0.3;
  cfg.label_confusion_rate = 0.25;
  ScanStats st;
  std::vector<std::uint8_t> truth;
  const sensors::PointCloud cloud = simulate_scan(rc, b, cfg, 0.0, pose, 3, &st, &truth);
  ASSERT_EQ(truth.size(), cloud.size());
  EXPECT_NEAR(static_cast<double>(st.dropped_random) / static_cast<double>(st.rays), 0.3, 0.01);
  EXPECT_EQ(st.returns + st.dropped_random + st.no_hit + st.below_min_range + st.dropped_grazing, st.rays);
  std::size_t wrong = 0, ground_to_veg = 0, ground_wrong = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.label[i] == truth[i]) continue;
    ++wrong;
    if (truth[i] == static_cast<std::uint8_t>(sensors::Label::kGround)) {
      ++ground_wrong;
      ground_to_veg += cloud.label[i] == static_cast<std::uint8_t>(sensors::Label::kVegetation);
    }
  }
  EXPECT_EQ(wrong, st.labels_confused);
  EXPECT_NEAR(static_cast<double>(wrong) / static_cast<double>(cloud.size()), 0.25, 0.01);
  // Plausible confusions: ground is mostly mistaken for vegetation (weight 4 of 7.7).
  EXPECT_GT(static_cast<double>(ground_to_veg) / static_cast<double>(ground_wrong), 0.4);
  for (float v : cloud.intensity) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 255.0f);
  }
  // Max range: walls beyond 10 m give no return; min range: nothing closer than 3 m.
  LidarConfig lim = ideal();
  lim.columns = 512;
  lim.max_range_m = 10.0;
  lim.min_range_m = 3.0;
  ScanStats sl;
  const sensors::PointCloud cl = simulate_scan(rc, b, lim, 0.0, pose, 3, &sl);
  EXPECT_GT(sl.no_hit, 0u);
  EXPECT_GT(sl.below_min_range, 0u);
  for (const auto& p : cl.xyz) {
    const double r = (p.cast<double>() - b.lidar_to_sensor.translation()).norm();
    EXPECT_LT(r, 10.05);
    EXPECT_GT(r, 2.9);
  }
}

TEST(SimulateScan, RejectsBadConfig) {
  const OusterBeams b = load_ouster_metadata(test::ouster_json());
  const World w = test::room(5, 5, 3);
  const RayCaster rc(w);
  LidarConfig c;
  c.max_range_m = 0.1;
  c.min_range_m = 0.5;
  EXPECT_THROW(simulate_scan(rc, b, c, 0, [](double) { return Eigen::Isometry3d::Identity(); }, 1, nullptr),
               std::invalid_argument);
  LidarConfig d;
  d.confusion_weights.resize(3);
  EXPECT_THROW(validate(d), std::invalid_argument);
}

}  // namespace
}  // namespace georeg::sim
