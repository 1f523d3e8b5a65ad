#include "georeg/io/dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "georeg/common/error.h"
#include "georeg/io/config.h"

namespace georeg::io {
namespace {
namespace fs = std::filesystem;

std::string test_dir(const std::string& name) {
  const fs::path p = fs::path(GEOREG_BINARY_DIR) / "test_io_dataset" / name;
  fs::remove_all(p);
  return p.string();
}

sensors::PointCloud make_cloud(int n, int seed) {
  sensors::PointCloud c;
  for (int i = 0; i < n; ++i) {
    c.xyz.emplace_back(0.1f * i + seed, -0.25f * i, 1.0f / (i + 1));
    c.time_s.push_back(1e-4f * i);
    c.ring.push_back(static_cast<std::uint16_t>(i % 128));
    c.label.push_back(static_cast<std::uint8_t>(i % 7));
  }
  return c;
}

struct Sample {
  DatasetInfo info;
  std::vector<sensors::Scan> scans;
  std::vector<sensors::ImuSample> imu;
  std::vector<sensors::GnssFix> gnss;
  std::vector<sensors::AttitudeSample> attitude;
  sensors::Trajectory truth, truth_scans;
};

Sample make_sample() {
  Sample s;
  s.info.crs = "urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016";
  s.info.origin = Eigen::Vector3d(356000.0, 5655000.0, 40.0);
  s.info.description = "unit test: \"quoted\", multi\nline";
  s.info.lidar.model = "VLP-16";
  s.info.lidar.rings = 16;
  s.info.lidar.columns = 1800;
  s.info.lidar.rate_hz = 10.0;
  s.info.lidar.T_body_lidar.translation = Eigen::Vector3d(0.1, -0.02, 0.15);
  s.info.lidar.T_body_lidar.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  s.info.imu.rate_hz = 400.0;
  s.info.imu.gyro_noise_density = 1.0 / 3.0 * 1e-4;
  s.info.gnss.lever_arm_m = Eigen::Vector3d(0.0, 0.05, 0.3);
  s.info.attitude.has_magnetometer = false;
  for (int i = 0; i < 3; ++i) {
    sensors::Scan sc;
    sc.index = static_cast<std::size_t>(i * 2);  // gaps are allowed
    sc.stamp = 1700000000.05 + 0.1 * i;
    sc.cloud = make_cloud(50 + i, i);
    s.scans.push_back(sc);
  }
  for (int i = 0; i < 40; ++i) {
    sensors::ImuSample m;
    m.t = 1700000000.0 + i / 400.0;
    m.gyro = Eigen::Vector3d(0.01 * i, -0.002, 1.0 / (i + 3));
    m.accel = Eigen::Vector3d(0.1, 0.2 * i, 9.80665 + 1e-7 * i);
    s.imu.push_back(m);
  }
  for (int i = 0; i < 5; ++i) {
    sensors::GnssFix f;
    f.t = 1700000000.0 + 0.1 * i;
    f.lat_deg = 51.0 + 1e-7 * i;
    f.lon_deg = 6.9 + 1.0 / 3.0 * 1e-6 * i;
    f.alt_m = 95.123456789 + i;
    f.cov_m2 = Eigen::Vector3d(0.25, 0.25, 1.0 + i);
    f.status = i == 4 ? sensors::GnssStatus::kGbas : sensors::GnssStatus::kFix;
    s.gnss.push_back(f);
  }
  for (int i = 0; i < 10; ++i) {
    sensors::AttitudeSample a;
    a.t = 1700000000.0 + 0.02 * i;
    a.q_enu_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
    s.attitude.push_back(a);
  }
  for (int i = 0; i < 20; ++i) {
    sensors::StampedPose p;
    p.t = 1700000000.0 + 0.005 * i;
    p.p = Eigen::Vector3d(356123.456789 + 0.01 * i, 5655432.1 - 0.001 * i, 90.0);
    p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()));
    s.truth.push_back(p);
  }
  for (const auto& sc : s.scans) {
    sensors::StampedPose p;
    p.t = sc.stamp;
    p.p = Eigen::Vector3d(356100.0 + sc.stamp - 1700000000.0, 5655400.0, 91.0);
    s.truth_scans.push_back(p);
  }
  return s;
}

void write_sample(const std::string& dir, const Sample& s) {
  DatasetWriter w(dir, s.info);
  for (const auto& sc : s.scans) w.append_scan(sc);
  w.write_imu(s.imu);
  for (const auto& f : s.gnss) w.append_gnss(f);
  sensors::GnssFix nofix;  // dropped on reading (counted)
  nofix.t = s.gnss.back().t + 0.1;
  nofix.lat_deg = nofix.lon_deg = nofix.alt_m = NAN;
  nofix.cov_m2.setConstant(NAN);
  nofix.status = sensors::GnssStatus::kNoFix;
  w.append_gnss(nofix);
  w.write_attitude(s.attitude);
  w.write_truth_trajectory(s.truth);
  w.write_truth_scans(s.truth_scans);
  std::ofstream(w.truth_model_dir() + "/city.gml") << "<CityModel/>";
  w.close();
}

TEST(Dataset, WriteThenReadIsFieldExact) {
  const std::string dir = test_dir("roundtrip");
  const Sample s = make_sample();
  write_sample(dir, s);

  const Dataset d = open_dataset(dir);
  EXPECT_EQ(d.dir, dir);
  EXPECT_EQ(dump_config(d.info), dump_config(s.info));  // every field of dataset.yaml
  EXPECT_EQ(d.info.crs, s.info.crs);
  EXPECT_EQ(d.info.origin, s.info.origin);
  EXPECT_EQ(d.info.description, s.info.description);
  EXPECT_EQ(d.info.lidar.T_body_lidar.translation, s.info.lidar.T_body_lidar.translation);
  EXPECT_EQ(d.info.lidar.T_body_lidar.rotation.coeffs(), s.info.lidar.T_body_lidar.rotation.coeffs());
  EXPECT_EQ(d.info.imu.gyro_noise_density, s.info.imu.gyro_noise_density);
  EXPECT_FALSE(d.info.attitude.has_magnetometer);

  ASSERT_EQ(d.num_scans(), s.scans.size());
  for (std::size_t i = 0; i < s.scans.size(); ++i) {
    EXPECT_EQ(d.scans[i].index, s.scans[i].index);
    EXPECT_EQ(d.scans[i].stamp, s.scans[i].stamp);
    const sensors::Scan sc = d.load_scan(i);
    EXPECT_EQ(sc.index, s.scans[i].index);
    EXPECT_EQ(sc.stamp, s.scans[i].stamp);
    ASSERT_EQ(sc.cloud.size(), s.scans[i].cloud.size());
    EXPECT_EQ(sc.cloud.xyz, s.scans[i].cloud.xyz);
    EXPECT_EQ(sc.cloud.time_s, s.scans[i].cloud.time_s);
    EXPECT_EQ(sc.cloud.ring, s.scans[i].cloud.ring);
    EXPECT_EQ(sc.cloud.label, s.scans[i].cloud.label);
  }
  EXPECT_TRUE(fs::exists(fs::path(dir) / "scans" / "000004.ply"));
  EXPECT_THROW(d.load_scan(3), std::out_of_range);

  ASSERT_EQ(d.imu.size(), s.imu.size());
  for (std::size_t i = 0; i < s.imu.size(); ++i) {
    EXPECT_EQ(d.imu[i].t, s.imu[i].t);
    EXPECT_EQ(d.imu[i].gyro, s.imu[i].gyro);
    EXPECT_EQ(d.imu[i].accel, s.imu[i].accel);
  }
  ASSERT_EQ(d.gnss.size(), s.gnss.size());
  EXPECT_EQ(d.gnss_dropped_no_fix, 1u);
  for (std::size_t i = 0; i < s.gnss.size(); ++i) {
    EXPECT_EQ(d.gnss[i].t, s.gnss[i].t);
    EXPECT_EQ(d.gnss[i].lat_deg, s.gnss[i].lat_deg);
    EXPECT_EQ(d.gnss[i].lon_deg, s.gnss[i].lon_deg);
    EXPECT_EQ(d.gnss[i].alt_m, s.gnss[i].alt_m);
    EXPECT_EQ(d.gnss[i].cov_m2, s.gnss[i].cov_m2);
    EXPECT_EQ(d.gnss[i].status, s.gnss[i].status);
  }
  ASSERT_EQ(d.attitude.size(), s.attitude.size());
  for (std::size_t i = 0; i < s.attitude.size(); ++i) {
    EXPECT_EQ(d.attitude[i].t, s.attitude[i].t);
    EXPECT_EQ(d.attitude[i].q_enu_body.coeffs(), s.attitude[i].q_enu_body.coeffs());
  }
  ASSERT_TRUE(d.truth_trajectory.has_value());
  ASSERT_EQ(d.truth_trajectory->size(), s.truth.size());
  for (std::size_t i = 0; i < s.truth.size(); ++i) {
    EXPECT_EQ((*d.truth_trajectory)[i].t, s.truth[i].t);
    EXPECT_EQ((*d.truth_trajectory)[i].p, s.truth[i].p);
    EXPECT_EQ((*d.truth_trajectory)[i].q.coeffs(), s.truth[i].q.coeffs());
  }
  ASSERT_TRUE(d.truth_scans.has_value());
  EXPECT_EQ(d.truth_scans->size(), s.scans.size());
  EXPECT_EQ(d.truth_model_dir(), (fs::path(dir) / "truth" / "model").string());
}

TEST(Dataset, OptionalSensorsMayBeAbsent) {
  const std::string dir = test_dir("minimal");
  DatasetInfo info;
  info.origin = Eigen::Vector3d(1, 2, 3);
  {
    DatasetWriter w(dir, info);
    sensors::Scan sc;
    sc.cloud = make_cloud(3, 0);
    w.append_scan(sc);
  }
  const Dataset d = open_dataset(dir);
  EXPECT_EQ(d.num_scans(), 1u);
  EXPECT_TRUE(d.imu.empty());
  EXPECT_TRUE(d.gnss.empty());
  EXPECT_TRUE(d.attitude.empty());
  EXPECT_FALSE(d.truth_trajectory.has_value());
  EXPECT_EQ(d.truth_model_dir(), "");
}

TEST(Dataset, WriterRefusesWhatTheReaderWould) {
  const std::string dir = test_dir("writer_checks");
  DatasetWriter w(dir, DatasetInfo{});
  sensors::Scan sc;
  sc.index = 5;
  sc.stamp = 10.0;
  sc.cloud = make_cloud(2, 0);
  w.append_scan(sc);
  sc.index = 5;
  sc.stamp = 11.0;
  EXPECT_THROW(w.append_scan(sc), std::invalid_argument);  // index not increasing
  sc.index = 6;
  sc.stamp = 10.0;
  EXPECT_THROW(w.append_scan(sc), std::invalid_argument);  // stamp not increasing
  sensors::ImuSample m;
  m.t = 1.0;
  w.append_imu(m);
  EXPECT_THROW(w.append_imu(m), std::invalid_argument);
  m.t = 2.0;
  m.gyro.x() = NAN;
  EXPECT_THROW(w.append_imu(m), std::invalid_argument);
  sensors::GnssFix f;
  f.lat_deg = NAN;
  EXPECT_THROW(w.append_gnss(f), std::invalid_argument);  // NaN with a fix
  sensors::AttitudeSample a;
  a.q_enu_body.coeffs() << 0, 0, 0, 2;
  EXPECT_THROW(w.append_attitude(a), std::invalid_argument);
  DatasetInfo bad;
  bad.origin.x() = NAN;
  EXPECT_THROW(w.write_info(bad), InputError);
}

// ---- bad input: one folder per check ---------------------------------------

struct Files {
  std::string yaml = "crs: EPSG:25832\norigin: [356000, 5655000, 0]\n";
  std::string scans = "index,stamp\n0,10.0\n1,10.1\n";
  std::string imu = "t,gx,gy,gz,ax,ay,az\n10.0,0,0,0,0,0,9.8\n10.01,0,0,0,0,0,9.8\n";
  std::string gnss = "t,lat,lon,alt,cov_xx,cov_yy,cov_zz,status\n10.0,51,6.9,100,1,1,4,0\n";
  std::string attitude = "t,qw,qx,qy,qz\n10.0,1,0,0,0\n";
  bool write_scan_files = true;
};

std::string make_folder(const std::string& name, const Files& f) {
  const std::string dir = test_dir(name);
  {
    DatasetWriter w(dir, DatasetInfo{});
    if (f.write_scan_files) {
      for (std::size_t i = 0; i < 3; ++i) {
        sensors::Scan sc;
        sc.index = i;
        sc.stamp = static_cast<double>(i);
        sc.cloud = make_cloud(2, 0);
        w.append_scan(sc);
      }
    }
  }
  auto put = [&](const char* file, const std::string& text) {
    if (text == "-") fs::remove(fs::path(dir) / file);
    else std::ofstream(fs::path(dir) / file, std::ios::binary | std::ios::trunc) << text;
  };
  put("dataset.yaml", f.yaml);
  put("scans.csv", f.scans);
  put("imu.csv", f.imu);
  put("gnss.csv", f.gnss);
  put("attitude.csv", f.attitude);
  return dir;
}

struct BadCase {
  const char* name;
  std::function<void(Files&)> edit;
  const char* file;      // error source ends with this
  const char* where;     // exact InputError::where()
  const char* message;   // substring of the message
};

TEST(Dataset, BadInputIsAClearError) {
  const BadCase cases[] = {
      {"missing_yaml", [](Files& f) { f.yaml = "-"; }, "dataset.yaml", "", "missing file"},
      {"missing_scans", [](Files& f) { f.scans = "-"; }, "scans.csv", "", "missing file"},
      {"missing_crs", [](Files& f) { f.yaml = "origin: [0, 0, 0]\n"; }, "dataset.yaml", "line 1: key 'crs'",
       "missing required key 'crs'"},
      {"missing_origin", [](Files& f) { f.yaml = "crs: EPSG:25832\n"; }, "dataset.yaml", "line 1: key 'origin'",
       "missing required key"},
      {"unknown_key", [](Files& f) { f.yaml += "lidar:\n  ringz: 16\n"; }, "dataset.yaml",
       "line 4: key 'lidar.ringz'", "unknown key"},
      {"nan_origin", [](Files& f) { f.yaml = "crs: EPSG:25832\norigin: [.nan, 0, 0]\n"; }, "dataset.yaml",
       "key 'origin'", "finite"},
      {"missing_ply", [](Files& f) { f.scans = "index,stamp\n0,10.0\n7,10.1\n"; }, "scans.csv",
       "line 3, column 'index'", "000007.ply is missing"},
      {"scan_time_back", [](Files& f) { f.scans = "index,stamp\n0,10.0\n1,9.9\n"; }, "scans.csv",
       "line 3, column 'stamp'", "time goes backwards"},
      {"scan_dup_stamp", [](Files& f) { f.scans = "index,stamp\n0,10.0\n1,10.0\n"; }, "scans.csv",
       "line 3, column 'stamp'", "duplicate stamp"},
      {"scan_index_order", [](Files& f) { f.scans = "index,stamp\n1,10.0\n0,10.1\n"; }, "scans.csv",
       "line 3, column 'index'", "strictly increasing indices"},
      {"scan_negative_index", [](Files& f) { f.scans = "index,stamp\n-1,10.0\n"; }, "scans.csv",
       "line 2, column 'index'", "expected an integer in [0,"},
      {"scan_nan_stamp", [](Files& f) { f.scans = "index,stamp\n0,nan\n"; }, "scans.csv",
       "line 2, column 'stamp'", "finite"},
      {"scan_missing_column", [](Files& f) { f.scans = "index,time\n0,1\n"; }, "scans.csv", "header",
       "missing column 'stamp'"},
      {"imu_nan", [](Files& f) { f.imu += "10.02,0,nan,0,0,0,9.8\n"; }, "imu.csv", "line 4, column 'gy'",
       "finite"},
      {"imu_time_back", [](Files& f) { f.imu += "10.005,0,0,0,0,0,9.8\n"; }, "imu.csv", "line 4, column 't'",
       "time goes backwards"},
      {"imu_dup", [](Files& f) { f.imu += "10.01,0,0,0,0,0,9.8\n"; }, "imu.csv", "line 4, column 't'",
       "duplicate stamp"},
      {"imu_columns", [](Files& f) { f.imu += "10.02,0,0,0,0,9.8\n"; }, "imu.csv", "line 4",
       "expected 7 fields"},
      {"imu_text", [](Files& f) { f.imu += "10.02,0,0,0,0,zero,9.8\n"; }, "imu.csv", "line 4, column 'ay'",
       "expected a number, got 'zero'"},
      {"gnss_status", [](Files& f) { f.gnss += "10.1,51,6.9,100,1,1,4,3\n"; }, "gnss.csv",
       "line 3, column 'status'", "expected an integer in [-1, 2], got 3"},
      {"gnss_nan_with_fix", [](Files& f) { f.gnss += "10.1,nan,6.9,100,1,1,4,0\n"; }, "gnss.csv", "line 3",
       "only status -1"},
      {"gnss_inf", [](Files& f) { f.gnss += "10.1,51,6.9,inf,1,1,4,-1\n"; }, "gnss.csv",
       "line 3, column 'alt'", "finite"},
      {"gnss_lat", [](Files& f) { f.gnss += "10.1,91,6.9,100,1,1,4,0\n"; }, "gnss.csv", "line 3, column 'lat'",
       "outside [-90, 90]"},
      {"gnss_cov", [](Files& f) { f.gnss += "10.1,51,6.9,100,1,-1,4,0\n"; }, "gnss.csv",
       "line 3, column 'cov_yy'", "negative variance"},
      {"gnss_time_back", [](Files& f) { f.gnss += "9.0,51,6.9,100,1,1,4,0\n"; }, "gnss.csv",
       "line 3, column 't'", "time goes backwards"},
      {"attitude_norm", [](Files& f) { f.attitude += "10.1,0.5,0,0,0\n"; }, "attitude.csv", "line 3",
       "unit quaternion"},
      {"attitude_dup", [](Files& f) { f.attitude += "10.0,1,0,0,0\n"; }, "attitude.csv", "line 3, column 't'",
       "duplicate stamp"},
      {"attitude_column", [](Files& f) { f.attitude = "t,w,x,y,z\n10.0,1,0,0,0\n"; }, "attitude.csv", "header",
       "missing column 'qw'"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    Files f;
    c.edit(f);
    const std::string dir = make_folder(c.name, f);
    try {
      open_dataset(dir);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string src = e.source();
      EXPECT_TRUE(src.size() >= std::strlen(c.file) && src.compare(src.size() - std::strlen(c.file), std::string::npos, c.file) == 0)
          << e.what();
      EXPECT_EQ(e.where(), c.where) << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
    }
  }
}

TEST(Dataset, NoFixRowsWithNanAreDroppedAndCounted) {
  Files f;
  f.gnss += "10.1,nan,nan,nan,nan,nan,nan,-1\n10.2,51.1,6.9,100,1,1,4,-1\n";
  const Dataset d = open_dataset(make_folder("nofix", f));
  ASSERT_EQ(d.gnss.size(), 2u);  // the no-fix row with values is kept (status says no fix)
  EXPECT_EQ(d.gnss_dropped_no_fix, 1u);
  EXPECT_EQ(d.gnss[1].status, sensors::GnssStatus::kNoFix);
  EXPECT_EQ(d.gnss[1].lat_deg, 51.1);
}

TEST(Dataset, NotAFolder) {
  EXPECT_THROW(open_dataset("/nonexistent/dataset"), InputError);
}

}  // namespace
}  // namespace georeg::io
