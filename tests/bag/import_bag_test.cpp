#include "georeg/bag/import_bag.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/expect_input_error.h"
#include "common/temp_dir.h"
#include "georeg/bag/ros_bag_file.h"
#include "georeg/geo/converter.h"

namespace georeg::bag {
namespace {

namespace fs = std::filesystem;
using georeg::testing::expect_input_error;

/// A small dataset: 6 scans at 10 Hz (from t = 0, the bag's edge case), IMU at
/// 100 Hz, GNSS at 5 Hz over Köln (one without fix), attitude at 20 Hz.
io::DatasetInfo bag_test_info() {
  io::DatasetInfo info;
  info.crs = "EPSG:25832";
  info.origin = Eigen::Vector3d(356000.0, 5655000.0, 50.0);
  info.lidar.T_body_lidar.translation = Eigen::Vector3d(0.1, 0.0, -0.2);
  return info;
}

std::string write_bag_test_dataset(const fs::path& dir) {
  io::DatasetWriter w(dir.string(), bag_test_info());
  for (int i = 0; i < 6; ++i) {
    sensors::Scan s;
    s.index = std::size_t(i);
    s.stamp = 0.1 * i;
    for (int k = 0; k < 200; ++k) {
      const double a = 0.0314 * k;
      s.cloud.xyz.emplace_back(float(10 * std::cos(a)), float(-10 * std::sin(a)), float(0.01 * k - 1.0));
      s.cloud.time_s.push_back(float(0.0005 * k));
      s.cloud.ring.push_back(std::uint16_t(k % 16));
      s.cloud.intensity.push_back(float(k));
      s.cloud.label.push_back(std::uint8_t(k % 3));
    }
    w.append_scan(s);
  }
  for (int i = 0; i < 60; ++i)
    w.append_imu({0.01 * i, Eigen::Vector3d(0.01 * i, -0.02, 0.003), Eigen::Vector3d(0.1, 0.2 * i, 9.81)});
  for (int i = 0; i < 3; ++i) {
    sensors::GnssFix f;
    f.t = 0.2 * i + 0.05;
    f.lat_deg = 50.99 + 1e-5 * i;
    f.lon_deg = 6.94 - 2e-5 * i;
    f.alt_m = 95.5 + i;
    f.cov_m2 = Eigen::Vector3d(4.0, 4.0, 9.0 + i);
    f.status = i == 1 ? sensors::GnssStatus::kSbas : sensors::GnssStatus::kFix;
    w.append_gnss(f);
  }
  for (int i = 0; i < 12; ++i)
    w.append_attitude({0.05 * i, Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()))});
  w.close();
  return dir.string();
}

TEST(ImportBag, ADatasetWrittenAsABagReadsBackTheSame) {
  const fs::path root = georeg::testing::test_temp_dir();
  const io::Dataset a = io::open_dataset(write_bag_test_dataset(root / "a"));
  const std::string bag = (root / "a.bag").string();
  EXPECT_GT(write_dataset_bag(a, bag, {}, true), 0u);

  const BagInspection insp = inspect_bag(bag, BagConfig{});
  EXPECT_EQ(insp.role("lidar").topic, "/os_cloud_node/points");
  EXPECT_EQ(insp.role("imu").topic, "/dji_sdk/imu");
  EXPECT_EQ(insp.role("gnss").topic, "/dji_sdk/gps_position");
  EXPECT_EQ(insp.role("attitude").topic, "/dji_sdk/attitude");
  EXPECT_FALSE(insp.attitude_from_imu);
  ASSERT_EQ(insp.topics.size(), 4u);
  for (const auto& t : insp.topics) {
    if (t.topic == "/os_cloud_node/points") {
      EXPECT_EQ(t.messages, 6u);
    }
  }
  const std::string text = bag_info_text(insp);
  EXPECT_NE(text.find("sensor_msgs/PointCloud2"), std::string::npos) << text;
  EXPECT_NE(text.find("only sensor_msgs/Imu topic"), std::string::npos) << text;

  const ImportStats st = import_bag(bag, (root / "b").string(), BagConfig{}, a.info, true);
  EXPECT_EQ(st.scans, 6u);
  EXPECT_EQ(st.imu, 60u);
  EXPECT_EQ(st.gnss, 3u);
  EXPECT_EQ(st.attitude, 12u);
  EXPECT_EQ(st.duplicates + st.out_of_order + st.late_scans + st.dropped_non_finite_points, 0u);
  const io::Dataset b = io::open_dataset((root / "b").string());
  EXPECT_EQ(b.info.crs, a.info.crs);
  EXPECT_EQ(b.info.lidar.T_body_lidar.translation, a.info.lidar.T_body_lidar.translation);
  ASSERT_EQ(b.num_scans(), a.num_scans());
  for (std::size_t i = 0; i < a.num_scans(); ++i) {
    EXPECT_NEAR(b.scans[i].stamp, a.scans[i].stamp, 1e-9);
    const auto ca = a.load_scan(i).cloud, cb = b.load_scan(i).cloud;
    ASSERT_EQ(cb.size(), ca.size());
    for (std::size_t k = 0; k < ca.size(); ++k) {
      ASSERT_EQ(cb.xyz[k], ca.xyz[k]);
      ASSERT_NEAR(cb.time_s[k], ca.time_s[k], 1e-9);
      ASSERT_EQ(cb.ring[k], ca.ring[k]);
      ASSERT_EQ(cb.label[k], ca.label[k]);
      ASSERT_EQ(cb.intensity[k], ca.intensity[k]);
    }
  }
  ASSERT_EQ(b.imu.size(), a.imu.size());
  for (std::size_t i = 0; i < a.imu.size(); ++i) {
    EXPECT_NEAR(b.imu[i].t, a.imu[i].t, 1e-9);
    EXPECT_EQ(b.imu[i].gyro, a.imu[i].gyro);
    EXPECT_EQ(b.imu[i].accel, a.imu[i].accel);
  }
  ASSERT_EQ(b.gnss.size(), a.gnss.size());
  for (std::size_t i = 0; i < a.gnss.size(); ++i) {
    EXPECT_DOUBLE_EQ(b.gnss[i].lat_deg, a.gnss[i].lat_deg);
    EXPECT_DOUBLE_EQ(b.gnss[i].lon_deg, a.gnss[i].lon_deg);
    EXPECT_DOUBLE_EQ(b.gnss[i].alt_m, a.gnss[i].alt_m);
    EXPECT_EQ(b.gnss[i].cov_m2, a.gnss[i].cov_m2);
    EXPECT_EQ(b.gnss[i].status, a.gnss[i].status);
  }
  ASSERT_EQ(b.attitude.size(), a.attitude.size());
  for (std::size_t i = 0; i < a.attitude.size(); ++i)
    EXPECT_LT(b.attitude[i].q_enu_body.angularDistance(a.attitude[i].q_enu_body), 1e-12);
}

TEST(ImportBag, WithoutADatasetYamlTheCrsOriginAndRatesAreMeasured) {
  const fs::path root = georeg::testing::test_temp_dir();
  const io::Dataset a = io::open_dataset(write_bag_test_dataset(root / "a"));
  const std::string bag = (root / "a.bag").string();
  write_dataset_bag(a, bag, {}, true);
  const ImportStats st = import_bag(bag, (root / "b").string(), BagConfig{}, std::nullopt, true);
  EXPECT_EQ(st.crs, "EPSG:25832");
  const io::Dataset b = io::open_dataset((root / "b").string());
  EXPECT_EQ(b.info.crs, "EPSG:25832");
  // The first fix, rounded to 100 m.
  const Eigen::Vector3d first = geo::GeoConverter("EPSG:25832").to_world(50.99, 6.94, 95.5);
  EXPECT_LE((first - b.info.origin).head<2>().cwiseAbs().maxCoeff(), 50.0);
  EXPECT_EQ(std::fmod(b.info.origin.x(), 100.0), 0.0);
  EXPECT_EQ(std::fmod(b.info.origin.y(), 100.0), 0.0);
  EXPECT_NEAR(b.info.lidar.rate_hz, 10.0, 1e-6);
  EXPECT_EQ(b.info.lidar.rings, 16);
  EXPECT_NEAR(b.info.imu.rate_hz, 100.0, 1e-6);
  EXPECT_NEAR(b.info.attitude.rate_hz, 20.0, 1e-6);
}

TEST(ImportBag, UtmZoneOfAPosition) {
  EXPECT_EQ(utm_crs_for(50.94, 6.96), "EPSG:25832");    // Köln
  EXPECT_EQ(utm_crs_for(52.52, 13.40), "EPSG:25833");   // Berlin
  EXPECT_EQ(utm_crs_for(40.71, -74.0), "EPSG:32618");   // New York
  EXPECT_EQ(utm_crs_for(-33.87, 151.21), "EPSG:32756"); // Sydney
  EXPECT_EQ(utm_crs_for(0.5, -177.0), "EPSG:32601");
}

TEST(ImportBag, DuplicatesOutOfOrderNoFixAndImuOrientationAreHandledAndCounted) {
  const fs::path root = georeg::testing::test_temp_dir();
  const std::string bag = (root / "messy.bag").string();
  {
    BagWriter w(bag);
    const double imu_t[] = {1.00, 1.01, 1.03, 1.02, 1.03, 1.04};  // 1.02 late, second 1.03 a duplicate
    for (const double t : imu_t) {
      MsgImu m;
      m.header.stamp = t;
      m.orientation = {0.0, 0.0, std::sin(0.25), std::cos(0.25)};  // yaw 0.5 rad
      m.angular_velocity = {t, 0, 0};
      w.write("/imu", 1.1, m);  // one receive time: the header decides
    }
    for (int i = 0; i < 4; ++i) {
      MsgNavSatFix f;
      f.header.stamp = 1.0 + 0.1 * i;
      f.status = i == 2 ? -1 : 0;
      f.latitude = i == 2 ? NAN : 50.9;
      f.longitude = 6.9;
      f.altitude = 100.0;
      f.position_covariance_type = 0;  // unknown: the configured sigma
      w.write("/fix", f.header.stamp, f);
    }
    // Header stamps out of order and doubled while the receive times increase.
    const double scan_t[] = {1.0, 1.2, 1.1, 1.3, 1.3};
    for (int i = 0; i < 5; ++i) {
      const double t = scan_t[i];
      sensors::PointCloud c;
      c.xyz = {{1, 2, 3}, {4, 5, 6}};
      c.time_s = {0.0f, 0.05f};
      MsgHeader h;
      h.stamp = t;
      w.write("/points", 1.01 + 0.05 * i, encode_ouster_point_cloud2(c, h));
    }
    MsgRange r;
    r.range = 10.0f;
    w.write("/height", 1.0, r);
    w.close();
  }
  BagConfig cfg;
  cfg.gnss_sigma_if_unknown_m = 3.0;
  const BagInspection insp = inspect_bag(bag, cfg);
  EXPECT_TRUE(insp.attitude_from_imu);
  EXPECT_EQ(insp.role("height").topic, "/height");
  const ImportStats st = import_bag(bag, (root / "d").string(), cfg, bag_test_info(), true);
  // IMU: 1.02 out of order, 1.03 twice (IMU and its attitude each): 2 + 2 counts.
  EXPECT_EQ(st.imu, 5u);
  EXPECT_EQ(st.attitude, 5u);
  EXPECT_EQ(st.scans, 4u);
  EXPECT_EQ(st.out_of_order, 2u + 1u);
  EXPECT_EQ(st.duplicates, 2u + 1u);
  EXPECT_EQ(st.gnss, 3u);
  EXPECT_EQ(st.gnss_no_fix, 1u);
  const io::Dataset d = io::open_dataset((root / "d").string());
  ASSERT_EQ(d.scans.size(), 4u);
  EXPECT_NEAR(d.scans[1].stamp, 1.1, 1e-9);
  EXPECT_NEAR(d.scans[2].stamp, 1.2, 1e-9);
  ASSERT_EQ(d.imu.size(), 5u);
  EXPECT_NEAR(d.imu[2].t, 1.02, 1e-9);
  EXPECT_NEAR(d.imu[2].gyro.x(), 1.02, 1e-12);
  EXPECT_NEAR(d.gnss[0].cov_m2.x(), 9.0, 1e-12);
  const double yaw = d.attitude[0].q_enu_body.toRotationMatrix().eulerAngles(2, 1, 0)[0];
  EXPECT_NEAR(yaw, 0.5, 1e-9);

  // The bag clock instead of the header: all IMU messages at 1.1 s are one,
  // the five clouds received 50 ms apart are five.
  cfg.stamp_source = StampSource::kBag;
  const ImportStats by_bag = import_bag(bag, (root / "e").string(), cfg, bag_test_info(), true);
  EXPECT_EQ(by_bag.imu, 1u);
  EXPECT_EQ(by_bag.duplicates, 5u + 5u);  // IMU and its attitude
  EXPECT_EQ(by_bag.scans, 5u);
  EXPECT_EQ(by_bag.out_of_order, 0u);
}

TEST(ImportBag, BadBagsAndTopicsAreInputErrorsNamingTheBag) {
  const fs::path root = georeg::testing::test_temp_dir();
  const io::Dataset a = io::open_dataset(write_bag_test_dataset(root / "a"));
  const std::string bag = (root / "a.bag").string();
  write_dataset_bag(a, bag, {}, true);

  const std::string text = (root / "text.bag").string();
  std::ofstream(text) << "not a bag\n";
  expect_input_error([&] { inspect_bag(text, {}); }, text, "", "cannot read it as a ROS1 bag");

  // Cut off in the middle: the index at the end is gone.
  const std::string cut = (root / "cut.bag").string();
  {
    std::ifstream in(bag, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  expect_input_error([&] { import_bag(cut, (root / "x").string(), {}, a.info, true); }, cut, "",
                     "truncated or unindexed");

  BagConfig wrong;
  wrong.topics.lidar = "/velodyne_points";
  expect_input_error([&] { inspect_bag(bag, wrong); }, bag, "bag.topics.lidar", "/velodyne_points is not in the bag");
  wrong.topics.lidar = "/dji_sdk/imu";
  expect_input_error([&] { inspect_bag(bag, wrong); }, bag, "bag.topics.lidar",
                     "carries sensor_msgs/Imu, expected sensor_msgs/PointCloud2");

  // A bag without point clouds.
  const std::string imu_only = (root / "imu.bag").string();
  {
    BagWriter w(imu_only);
    MsgImu m;
    m.header.stamp = 1.0;
    w.write("/imu", 1.0, m);
  }
  expect_input_error([&] { inspect_bag(imu_only, {}); }, imu_only, "bag.topics.lidar",
                     "no sensor_msgs/PointCloud2 topic");
}

}  // namespace
}  // namespace georeg::bag
