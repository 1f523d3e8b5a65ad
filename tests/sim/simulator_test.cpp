// End-to-end simulation: a tiny scenario into a dataset folder that io reads
// back, byte-identical for the same seed, GNSS in lat/lon/ellipsoidal height,
// multipath larger in the canyon than in the open, bad flights rejected.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/geo/converter.h"
#include "georeg/io/dataset.h"
#include "georeg/sim/city_generator.h"
#include "georeg/sim/gauss_markov.h"
#include "georeg/sim/simulator.h"

namespace georeg::sim {
namespace {

namespace fs = std::filesystem;

std::string out_dir(const std::string& name) {
  const fs::path p = fs::path(GEOREG_BINARY_DIR) / "test_simulator" / name;
  fs::remove_all(p);
  return p.string();
}

/// The ci preset cut down further so a full run (city, world, model files,
/// LiDAR, sensors) takes a few seconds.
ScenarioConfig tiny() {
  ScenarioConfig s = scenario_preset("ci");
  s.city.size_x_m = 160.0;
  s.city.size_y_m = 160.0;
  s.flight.duration_s = 3.0;
  s.flight.hover_interval_s = 0.0;
  s.lidar.columns = 128;
  s.truth_model.als_config.density_pts_m2 = 0.5;
  s.lidar_metadata = std::string(GEOREG_SHARED_DATA_DIR) + "/lidar/OS-0-128-U1_v2.3.0_1024x10.json";
  return s;
}

std::uint64_t fnv1a(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::uint64_t h = 1469598103934665603ull;
  char buf[1 << 16];
  while (f) {
    f.read(buf, sizeof buf);
    for (std::streamsize i = 0; i < f.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;
    }
  }
  return h;
}

std::map<std::string, std::uint64_t> hash_folder(const std::string& dir) {
  std::map<std::string, std::uint64_t> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "simulation_summary.json")  // holds wall times
      out[fs::relative(e.path(), dir).string()] = fnv1a(e.path().string());
  return out;
}

TEST(Simulator, TinyRunWritesACompleteDatasetThatTheReaderAccepts) {
  const std::string dir = out_dir("tiny");
  SimulateOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  const SimulationSummary sum = simulate(tiny(), opt);
  for (const char* f : {"dataset.yaml", "scans.csv", "imu.csv", "gnss.csv", "attitude.csv", "truth/trajectory.tum",
                        "truth/scans.tum", "truth/gnss_truth.csv", "truth/imu_bias.csv", "truth/scenario.yaml",
                        "truth/model/city.gml", "truth/model/dem.tif", "truth/model/als.las",
                        "simulation_summary.json"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;

  const io::Dataset d = io::open_dataset(dir);
  EXPECT_EQ(d.info.crs, "EPSG:25832");
  EXPECT_EQ(d.info.lidar.rings, 128);
  EXPECT_EQ(d.info.lidar.columns, 128);
  EXPECT_EQ(d.num_scans(), sum.scans);
  EXPECT_EQ(d.num_scans(), 30u);  // 3 s at 10 Hz
  EXPECT_NEAR(d.imu.size(), 3.0 * 200.0 + 1.0, 1.0);
  EXPECT_NEAR(d.attitude.size(), 3.0 * 50.0 + 1.0, 1.0);
  EXPECT_TRUE(d.info.attitude.has_magnetometer);
  ASSERT_TRUE(d.truth_trajectory.has_value());
  ASSERT_TRUE(d.truth_scans.has_value());
  ASSERT_GE(d.truth_trajectory->size(), 2u);
  EXPECT_LE((*d.truth_trajectory)[1].t - (*d.truth_trajectory)[0].t, 1.0 / 200.0 + 1e-9);
  ASSERT_EQ(d.truth_scans->size(), d.num_scans());
  for (std::size_t i = 0; i < d.num_scans(); ++i) EXPECT_DOUBLE_EQ((*d.truth_scans)[i].t, d.scans[i].stamp);
  // Truth is in the world CRS (UTM easting ~ 364 km), not in the map frame.
  EXPECT_GT((*d.truth_trajectory)[0].p.x(), 3.0e5);
  const sensors::Scan scan = d.load_scan(10);
  EXPECT_GT(scan.cloud.size(), 1000u);
  EXPECT_TRUE(scan.cloud.has_time());
  EXPECT_TRUE(scan.cloud.has_label());
  EXPECT_EQ(sum.points > 0, true);
  EXPECT_GT(sum.path_length_m, 0.5);
}

TEST(Simulator, SameSeedGivesAByteIdenticalDatasetAnotherSeedDoesNot) {
  SimulateOptions opt;
  opt.quiet = true;
  ScenarioConfig s = tiny();
  s.flight.duration_s = 1.5;
  opt.out_dir = out_dir("seed_a");
  simulate(s, opt);
  const auto a = hash_folder(opt.out_dir);
  opt.out_dir = out_dir("seed_b");
  simulate(s, opt);
  const auto b = hash_folder(opt.out_dir);
  s.seed = 2;
  opt.out_dir = out_dir("seed_c");
  simulate(s, opt);
  const auto c = hash_folder(opt.out_dir);
  ASSERT_GT(a.size(), 20u);  // dataset.yaml, CSVs, 15 scans, truth files, model files
  EXPECT_EQ(a, b);
  ASSERT_TRUE(c.count("gnss.csv"));
  EXPECT_NE(a.at("gnss.csv"), c.at("gnss.csv"));
  EXPECT_NE(a.at("scans/000005.ply"), c.at("scans/000005.ply"));
}

TEST(Simulator, GnssIsLatLonWithEllipsoidalHeightsOfTheMeasuredPosition) {
  const std::string dir = out_dir("gnss");
  ScenarioConfig s = tiny();
  s.write_scans = false;
  s.flight.duration_s = 20.0;
  s.gnss.dropout_share = 0.0;
  SimulateOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  simulate(s, opt);
  const io::Dataset d = io::open_dataset(dir);
  ASSERT_GT(d.gnss.size(), 90u);
  // Measured world positions from the truth file.
  std::ifstream f(fs::path(dir) / "truth/gnss_truth.csv");
  std::string line;
  std::getline(f, line);
  std::vector<Eigen::Vector3d> measured;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v[21] > 0.5) measured.emplace_back(v[4], v[5], v[6]);  // has_fix
  }
  ASSERT_EQ(measured.size(), d.gnss.size());
  const geo::GeoConverter geo("EPSG:25832");
  for (std::size_t k = 0; k < d.gnss.size(); k += 7) {
    const auto& fix = d.gnss[k];
    EXPECT_GT(fix.lat_deg, 50.0);
    EXPECT_LT(fix.lat_deg, 51.5);
    EXPECT_GT(fix.lon_deg, 6.5);
    EXPECT_LT(fix.lon_deg, 7.5);
    const Eigen::Vector3d w = geo.to_world(fix.lat_deg, fix.lon_deg, fix.alt_m);
    EXPECT_LT((w - measured[k]).norm(), 0.01) << k;
    // Ellipsoidal = normal height + geoid undulation (~47 m in Bonn).
    EXPECT_NEAR(fix.alt_m - measured[k].z(), geo.geoid_undulation(fix.lat_deg, fix.lon_deg), 0.01);
    EXPECT_GT(fix.alt_m - measured[k].z(), 40.0);
    EXPECT_GT(fix.cov_m2.z(), fix.cov_m2.x());  // vertical reported worse than horizontal
  }
}

// The multipath offset follows the blocked sky with the receiver's time
// constant (gnss.multipath_tau_s): the epochs are ranked by the sky fraction
// low-passed with that constant (what the antenna has "seen" lately), and the
// most blocked quarter of the same flight must show clearly larger multipath
// than the least blocked one. Ranked by the instantaneous fraction instead, the
// 8 s lag on a 60 s flight hides the relation (5.4 vs 3.6 m in an earlier run).
TEST(Simulator, MultipathIsLargerWhereTheTrueWorldBlocksTheSky) {
  ScenarioConfig s = scenario_preset("ci");
  s.write_scans = false;
  s.visit_canyon_streets = true;
  // At roof level of the ci city (4-40 m buildings): open sky above the low
  // blocks, blocked sky between the tall ones and in the canyon street. (At
  // 7-12 m nearly every epoch is beyond multipath_full_fraction: no contrast.)
  s.flight.height_agl_m = 25.0;
  s.flight.height_variation_m = 5.0;
  // Heights change freely between route points (the contrast this test needs).
  s.flight.max_grade = 2.0;
  s.flight.height_smoothing_m = 0.0;
  s.flight.duration_s = 60.0;
  s.gnss.outlier_share = 0.0;
  SimulateOptions opt;
  opt.out_dir = out_dir("canyon");
  opt.quiet = true;
  const SimulationSummary sum = simulate(s, opt);
  std::ifstream f(fs::path(opt.out_dir) / "truth/gnss_truth.csv");
  std::string line;
  std::getline(f, line);
  std::vector<std::pair<double, double>> sky_mp;  // low-passed blocked fraction, |multipath| horizontal
  double f_lp = -1.0, t_prev = 0.0;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    const double t = v[0], f_now = v[19];
    if (f_lp < 0.0) {
      f_lp = f_now;
    } else {
      const double alpha = 1.0 - std::exp(-(t - t_prev) / s.gnss.multipath_tau_s);
      f_lp += alpha * (f_now - f_lp);
    }
    t_prev = t;
    sky_mp.emplace_back(f_lp, std::hypot(v[10], v[11]));
  }
  ASSERT_GT(sky_mp.size(), 200u);
  std::sort(sky_mp.begin(), sky_mp.end());
  const std::size_t q = sky_mp.size() / 4;
  double low = 0.0, high = 0.0, f_low = 0.0, f_high = 0.0;
  for (std::size_t i = 0; i < q; ++i) {
    low += sky_mp[i].second / q;
    high += sky_mp[sky_mp.size() - 1 - i].second / q;
    f_low += sky_mp[i].first / q;
    f_high += sky_mp[sky_mp.size() - 1 - i].first / q;
  }
  std::printf("[figures] multipath: least blocked quarter (sky %.2f) %.2f m, most blocked (sky %.2f) %.2f m\n", f_low,
              low, f_high, high);
  ASSERT_GT(f_high, f_low + 0.1) << "the flight saw no variation of the sky";
  EXPECT_GT(high, 1.5 * low + 0.3);
  EXPECT_LE(sum.gnss_max_multipath_m, s.gnss.multipath_max_m * (1.0 + 4.0 * s.gnss.multipath_variation));
}

TEST(Simulator, NoMagnetometerIsDeclaredAndYawIsZero) {
  ScenarioConfig s = tiny();
  s.write_scans = false;
  s.attitude.has_magnetometer = false;
  SimulateOptions opt;
  opt.out_dir = out_dir("nomag");
  opt.quiet = true;
  simulate(s, opt);
  const io::Dataset d = io::open_dataset(opt.out_dir);
  EXPECT_FALSE(d.info.attitude.has_magnetometer);
  ASSERT_FALSE(d.attitude.empty());
  for (const auto& a : d.attitude) {
    const Eigen::Matrix3d R = a.q_enu_body.toRotationMatrix();
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.0, 1e-6);
  }
}

TEST(Simulator, WaypointInsideABuildingOfTheCityIsRejected) {
  ScenarioConfig s = tiny();
  s.write_scans = false;
  const City city = generate_city(s.city, stream_seed(s.seed, "city"));
  ASSERT_FALSE(city.buildings.empty());
  // The centre of the tallest building, in the map frame.
  const BuildingInfo* tall = &city.buildings[0];
  for (const auto& b : city.buildings)
    if (b.top_z - b.ground_z > tall->top_z - tall->ground_z) tall = &b;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& v : tall->footprint[0]) c += v;
  c = c / static_cast<double>(tall->footprint[0].size()) - city.origin.head<2>();
  s.flight.route = RouteMode::kWaypoints;
  s.flight.waypoints.x_m = {c.x(), c.x() + 1.0};
  s.flight.waypoints.y_m = {c.y(), c.y()};
  s.flight.height_agl_m = 3.0;
  SimulateOptions opt;
  opt.out_dir = out_dir("inside");
  opt.quiet = true;
  try {
    simulate(s, opt);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), InputError::field("flight.waypoints[0]")) << e.what();
  }
}

}  // namespace
}  // namespace georeg::sim
