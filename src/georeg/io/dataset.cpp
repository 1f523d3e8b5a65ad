#include "georeg/io/dataset.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/config.h"
#include "georeg/io/csv.h"
#include "georeg/io/number_text.h"
#include "georeg/io/ply.h"
#include "georeg/io/tum.h"

namespace georeg::io {
namespace fs = std::filesystem;

namespace {

constexpr const char* kInfoFile = "dataset.yaml";
constexpr const char* kScansFile = "scans.csv";
constexpr const char* kImuFile = "imu.csv";
constexpr const char* kGnssFile = "gnss.csv";
constexpr const char* kAttitudeFile = "attitude.csv";
constexpr const char* kTruthTrajectory = "truth/trajectory.tum";
constexpr const char* kTruthScans = "truth/scans.tum";
constexpr const char* kTruthModel = "truth/model";
/// Accepted | |q| - 1 | of an attitude quaternion before normalisation.
constexpr double kQuatNormTolerance = 1e-3;
/// Largest scan index (file names stay a handful of digits).
constexpr long long kMaxScanIndex = 999999999;

std::string join(const std::string& dir, const char* name) { return (fs::path(dir) / name).string(); }

/// Checks strictly increasing time at the reader's current row.
void check_time(const CsvReader& r, std::size_t col, double t, const double* previous) {
  if (!previous) return;
  if (t == *previous)
    r.fail(col, "duplicate stamp " + format_time(t) + " (expected strictly increasing time)");
  if (t < *previous)
    r.fail(col, "time goes backwards: " + format_time(t) + " after " + format_time(*previous));
}

std::vector<ScanEntry> read_scans_csv(const std::string& dir) {
  const std::string path = join(dir, kScansFile);
  if (!fs::exists(path)) throw InputError(path, "", "missing file: every dataset needs scans.csv (index, stamp)");
  CsvReader r(path);
  const std::size_t ci = r.column("index"), cs = r.column("stamp");
  std::vector<ScanEntry> scans;
  while (r.next()) {
    ScanEntry e;
    e.index = static_cast<std::size_t>(r.get_int(ci, 0, kMaxScanIndex));
    e.stamp = r.get_finite(cs);
    if (!scans.empty()) {
      if (e.index <= scans.back().index)
        r.fail(ci, "scan index " + std::to_string(e.index) + " after " + std::to_string(scans.back().index) +
                       " (expected strictly increasing indices)");
      check_time(r, cs, e.stamp, &scans.back().stamp);
    }
    const fs::path ply = fs::path(dir) / "scans" / scan_file_name(e.index);
    if (!fs::exists(ply)) r.fail(ci, "scan file " + ply.string() + " is missing");
    scans.push_back(e);
  }
  return scans;
}

std::vector<sensors::ImuSample> read_imu_csv(const std::string& path) {
  CsvReader r(path);
  const std::size_t c[7] = {r.column("t"),  r.column("gx"), r.column("gy"), r.column("gz"),
                            r.column("ax"), r.column("ay"), r.column("az")};
  std::vector<sensors::ImuSample> out;
  while (r.next()) {
    sensors::ImuSample s;
    s.t = r.get_finite(c[0]);
    check_time(r, c[0], s.t, out.empty() ? nullptr : &out.back().t);
    for (int k = 0; k < 3; ++k) {
      s.gyro[k] = r.get_finite(c[1 + k]);
      s.accel[k] = r.get_finite(c[4 + k]);
    }
    out.push_back(s);
  }
  return out;
}

std::vector<sensors::GnssFix> read_gnss_csv(const std::string& path, std::size_t* dropped) {
  CsvReader r(path);
  const std::size_t ct = r.column("t"), clat = r.column("lat"), clon = r.column("lon"), calt = r.column("alt");
  const std::size_t ccov[3] = {r.column("cov_xx"), r.column("cov_yy"), r.column("cov_zz")};
  const std::size_t cst = r.column("status");
  std::vector<sensors::GnssFix> out;
  double last_t = 0.0;
  bool have_last = false;
  while (r.next()) {
    sensors::GnssFix f;
    f.t = r.get_finite(ct);
    check_time(r, ct, f.t, have_last ? &last_t : nullptr);
    last_t = f.t;
    have_last = true;
    const long long st = r.get_int(cst, -1, 2);  // sensor_msgs/NavSatStatus
    f.status = static_cast<sensors::GnssStatus>(st);
    const std::size_t value_cols[6] = {clat, clon, calt, ccov[0], ccov[1], ccov[2]};
    double v[6];
    bool any_nan = false;
    for (int k = 0; k < 6; ++k) {
      v[k] = r.get_double(value_cols[k]);
      if (std::isinf(v[k])) r.fail(value_cols[k], "expected a finite number, got '" + r.field(value_cols[k]) + "'");
      any_nan |= std::isnan(v[k]);
    }
    if (any_nan) {
      if (f.status != sensors::GnssStatus::kNoFix)
        r.fail_line("NaN value in a row with status " + std::to_string(st) +
                    " (only status -1, no fix, may carry NaN)");
      ++*dropped;
      continue;
    }
    if (v[0] < -90.0 || v[0] > 90.0) r.fail(clat, "latitude " + format_shortest(v[0]) + " outside [-90, 90]");
    if (v[1] < -180.0 || v[1] > 180.0) r.fail(clon, "longitude " + format_shortest(v[1]) + " outside [-180, 180]");
    for (int k = 0; k < 3; ++k)
      if (v[3 + k] < 0.0) r.fail(ccov[k], "negative variance " + format_shortest(v[3 + k]));
    f.lat_deg = v[0];
    f.lon_deg = v[1];
    f.alt_m = v[2];
    f.cov_m2 = Eigen::Vector3d(v[3], v[4], v[5]);
    out.push_back(f);
  }
  return out;
}

std::vector<sensors::AttitudeSample> read_attitude_csv(const std::string& path) {
  CsvReader r(path);
  const std::size_t ct = r.column("t"), cw = r.column("qw"), cx = r.column("qx"), cy = r.column("qy"),
                    cz = r.column("qz");
  std::vector<sensors::AttitudeSample> out;
  while (r.next()) {
    sensors::AttitudeSample a;
    a.t = r.get_finite(ct);
    check_time(r, ct, a.t, out.empty() ? nullptr : &out.back().t);
    a.q_enu_body = Eigen::Quaterniond(r.get_finite(cw), r.get_finite(cx), r.get_finite(cy), r.get_finite(cz));
    const double n = a.q_enu_body.norm();
    if (!(std::abs(n - 1.0) <= kQuatNormTolerance))
      r.fail_line("expected a unit quaternion (qw, qx, qy, qz), got norm " + format_shortest(n));
    if (std::abs(n - 1.0) > 1e-12) a.q_enu_body.normalize();
    out.push_back(a);
  }
  return out;
}

void check_info(const DatasetInfo& info, const std::string& where) {
  if (info.crs.empty()) throw InputError(where, "key 'crs'", "expected a CRS name such as EPSG:25832");
  if (!info.origin.allFinite()) throw InputError(where, "key 'origin'", "expected a finite origin [x, y, z]");
}

}  // namespace

Eigen::Isometry3d Extrinsic::isometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = translation;
  return T;
}

Extrinsic Extrinsic::from_isometry(const Eigen::Isometry3d& T) {
  Extrinsic e;
  e.translation = T.translation();
  e.rotation = Eigen::Quaterniond(T.rotation());
  return e;
}

std::string scan_file_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06zu.ply", index);
  return buf;
}

std::string Dataset::scan_path(std::size_t i) const {
  if (i >= scans.size())
    throw std::out_of_range("Dataset: scan " + std::to_string(i) + " of " + std::to_string(scans.size()));
  return (fs::path(dir) / "scans" / scan_file_name(scans[i].index)).string();
}

sensors::Scan Dataset::load_scan(std::size_t i) const {
  sensors::Scan s;
  const std::string path = scan_path(i);
  s.index = scans[i].index;
  s.stamp = scans[i].stamp;
  s.cloud = read_scan_ply(path);
  s.frame = "lidar";
  return s;
}

std::string Dataset::truth_model_dir() const {
  const fs::path p = fs::path(dir) / kTruthModel;
  return fs::is_directory(p) ? p.string() : std::string();
}

Dataset open_dataset(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "", "not a dataset folder (no such directory)");
  Dataset d;
  d.dir = dir;
  const std::string info_path = join(dir, kInfoFile);
  if (!fs::exists(info_path))
    throw InputError(info_path, "", "missing file: every dataset needs dataset.yaml (crs, origin, sensors)");
  load_config_file(info_path, d.info);
  check_info(d.info, info_path);
  d.scans = read_scans_csv(dir);

  const std::string imu = join(dir, kImuFile), gnss = join(dir, kGnssFile), att = join(dir, kAttitudeFile);
  if (fs::exists(imu)) d.imu = read_imu_csv(imu);
  else spdlog::info("dataset {}: no {} (no IMU)", dir, kImuFile);
  if (fs::exists(gnss)) d.gnss = read_gnss_csv(gnss, &d.gnss_dropped_no_fix);
  else spdlog::info("dataset {}: no {} (no GNSS)", dir, kGnssFile);
  if (d.gnss_dropped_no_fix)
    spdlog::info("dataset {}: dropped {} GNSS rows without fix (status -1, NaN values)", dir, d.gnss_dropped_no_fix);
  if (fs::exists(att)) d.attitude = read_attitude_csv(att);
  else spdlog::info("dataset {}: no {} (no attitude)", dir, kAttitudeFile);

  const std::string tt = join(dir, kTruthTrajectory), ts = join(dir, kTruthScans);
  if (fs::exists(tt)) d.truth_trajectory = read_tum(tt);
  if (fs::exists(ts)) d.truth_scans = read_tum(ts);
  spdlog::debug("dataset {}: {} scans, {} IMU, {} GNSS, {} attitude samples", dir, d.scans.size(), d.imu.size(),
                d.gnss.size(), d.attitude.size());
  return d;
}

// ---- writer ----------------------------------------------------------------

struct DatasetWriter::Impl {
  std::string dir;
  std::unique_ptr<CsvWriter> scans, imu, gnss, attitude;
  bool have_scan = false, have_imu = false, have_gnss = false, have_att = false;
  std::size_t last_index = 0;
  double last_stamp = 0, last_imu = 0, last_gnss = 0, last_att = 0;

  CsvWriter& open(std::unique_ptr<CsvWriter>& w, const char* name, std::vector<std::string> header) {
    if (!w) w = std::make_unique<CsvWriter>(join(dir, name), std::move(header));
    return *w;
  }
};

namespace {
void check_increasing(const char* what, double t, bool have, double last) {
  if (!std::isfinite(t)) throw std::invalid_argument(std::string("DatasetWriter: non-finite ") + what + " time");
  if (have && !(t > last))
    throw std::invalid_argument(std::string("DatasetWriter: ") + what + " time " + format_time(t) +
                                " does not come after " + format_time(last));
}
}  // namespace

DatasetWriter::DatasetWriter(const std::string& dir, const DatasetInfo& info) : impl_(std::make_unique<Impl>()) {
  impl_->dir = dir;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "scans", ec);
  if (ec) throw InputError(dir, "", "cannot create the dataset folder: " + ec.message());
  write_info(info);
  impl_->open(impl_->scans, kScansFile, {"index", "stamp"});
}

DatasetWriter::~DatasetWriter() {
  try {
    close();
  } catch (...) {
  }
}

const std::string& DatasetWriter::dir() const { return impl_->dir; }

void DatasetWriter::write_info(const DatasetInfo& info) {
  check_info(info, "DatasetInfo");
  const std::string path = join(impl_->dir, kInfoFile);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "", "cannot create dataset.yaml");
  out << "# georeg dataset folder (DESIGN.md section 5)\n" << dump_config(info);
  out.close();
  if (!out) throw std::runtime_error("DatasetWriter: writing " + path + " failed");
}

void DatasetWriter::append_scan(const sensors::Scan& scan) {
  Impl& m = *impl_;
  if (m.have_scan && scan.index <= m.last_index)
    throw std::invalid_argument("DatasetWriter: scan index " + std::to_string(scan.index) + " after " +
                                std::to_string(m.last_index));
  if (scan.index > static_cast<std::size_t>(kMaxScanIndex))
    throw std::invalid_argument("DatasetWriter: scan index too large");
  check_increasing("scan", scan.stamp, m.have_scan, m.last_stamp);
  scan.cloud.check_consistent();
  write_scan_ply((fs::path(m.dir) / "scans" / scan_file_name(scan.index)).string(), scan.cloud);
  m.scans->add_int(static_cast<long long>(scan.index)).add_time(scan.stamp).end_row();
  m.have_scan = true;
  m.last_index = scan.index;
  m.last_stamp = scan.stamp;
}

void DatasetWriter::append_imu(const sensors::ImuSample& s) {
  Impl& m = *impl_;
  check_increasing("IMU", s.t, m.have_imu, m.last_imu);
  if (!s.gyro.allFinite() || !s.accel.allFinite())
    throw std::invalid_argument("DatasetWriter: non-finite IMU sample at t = " + format_time(s.t));
  CsvWriter& w = m.open(m.imu, kImuFile, {"t", "gx", "gy", "gz", "ax", "ay", "az"});
  w.add_time(s.t).add(s.gyro.x()).add(s.gyro.y()).add(s.gyro.z());
  w.add(s.accel.x()).add(s.accel.y()).add(s.accel.z()).end_row();
  m.have_imu = true;
  m.last_imu = s.t;
}

void DatasetWriter::append_gnss(const sensors::GnssFix& f) {
  Impl& m = *impl_;
  check_increasing("GNSS", f.t, m.have_gnss, m.last_gnss);
  const int st = static_cast<int>(f.status);
  if (st < -1 || st > 2) throw std::invalid_argument("DatasetWriter: GNSS status " + std::to_string(st));
  const double v[6] = {f.lat_deg, f.lon_deg, f.alt_m, f.cov_m2.x(), f.cov_m2.y(), f.cov_m2.z()};
  for (double x : v) {
    if (std::isinf(x) || (std::isnan(x) && f.status != sensors::GnssStatus::kNoFix))
      throw std::invalid_argument("DatasetWriter: non-finite GNSS value at t = " + format_time(f.t) +
                                  " (NaN is allowed only with status -1, no fix)");
  }
  if ((f.cov_m2.array() < 0.0).any()) throw std::invalid_argument("DatasetWriter: negative GNSS variance");
  CsvWriter& w = m.open(m.gnss, kGnssFile, {"t", "lat", "lon", "alt", "cov_xx", "cov_yy", "cov_zz", "status"});
  w.add_time(f.t);
  for (double x : v) w.add(x);
  w.add_int(st).end_row();
  m.have_gnss = true;
  m.last_gnss = f.t;
}

void DatasetWriter::append_attitude(const sensors::AttitudeSample& a) {
  Impl& m = *impl_;
  check_increasing("attitude", a.t, m.have_att, m.last_att);
  const double n = a.q_enu_body.norm();
  if (!(std::abs(n - 1.0) <= kQuatNormTolerance))
    throw std::invalid_argument("DatasetWriter: attitude quaternion of norm " + format_shortest(n));
  CsvWriter& w = m.open(m.attitude, kAttitudeFile, {"t", "qw", "qx", "qy", "qz"});
  const Eigen::Quaterniond& q = a.q_enu_body;
  w.add_time(a.t).add(q.w()).add(q.x()).add(q.y()).add(q.z()).end_row();
  m.have_att = true;
  m.last_att = a.t;
}

void DatasetWriter::write_imu(const std::vector<sensors::ImuSample>& samples) {
  impl_->open(impl_->imu, kImuFile, {"t", "gx", "gy", "gz", "ax", "ay", "az"});
  for (const auto& s : samples) append_imu(s);
}

void DatasetWriter::write_gnss(const std::vector<sensors::GnssFix>& fixes) {
  impl_->open(impl_->gnss, kGnssFile, {"t", "lat", "lon", "alt", "cov_xx", "cov_yy", "cov_zz", "status"});
  for (const auto& f : fixes) append_gnss(f);
}

void DatasetWriter::write_attitude(const std::vector<sensors::AttitudeSample>& samples) {
  impl_->open(impl_->attitude, kAttitudeFile, {"t", "qw", "qx", "qy", "qz"});
  for (const auto& a : samples) append_attitude(a);
}

void DatasetWriter::write_truth_trajectory(const sensors::Trajectory& body_in_world) {
  fs::create_directories(fs::path(impl_->dir) / "truth");
  write_tum(join(impl_->dir, kTruthTrajectory), body_in_world);
}

void DatasetWriter::write_truth_scans(const sensors::Trajectory& body_in_world_at_scans) {
  fs::create_directories(fs::path(impl_->dir) / "truth");
  write_tum(join(impl_->dir, kTruthScans), body_in_world_at_scans);
}

std::string DatasetWriter::truth_model_dir() {
  const fs::path p = fs::path(impl_->dir) / kTruthModel;
  fs::create_directories(p);
  return p.string();
}

void DatasetWriter::close() {
  for (auto* w : {&impl_->scans, &impl_->imu, &impl_->gnss, &impl_->attitude})
    if (*w) (*w)->close();
}

}  // namespace georeg::io
