#include "georeg/odometry/run_odometry.h"

#include <algorithm>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <variant>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/ply.h"
#include "georeg/io/pointfile_cloud.h"
#include "georeg/io/tum.h"

namespace georeg::odometry {

const char* skip_reason_name(SkipReason r) {
  switch (r) {
    case SkipReason::kNone: return "none";
    case SkipReason::kEmpty: return "empty";
    case SkipReason::kOutsideImu: return "outside-imu";
    case SkipReason::kNoPose: return "no-pose";
  }
  return "?";
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

namespace {

constexpr std::size_t kLoggedSkips = 10;

sensors::ImuNoise noise_of(const io::DatasetInfo& info) {
  sensors::ImuNoise n;
  n.gyro_noise_density = info.imu.gyro_noise_density;
  n.accel_noise_density = info.imu.accel_noise_density;
  n.gyro_bias_random_walk = info.imu.gyro_random_walk;
  n.accel_bias_random_walk = info.imu.accel_random_walk;
  return n;
}

/// Dataset::load_scan, but NaN / Inf points are kept so that the odometry
/// counts them (the PLY reader drops them by default).
sensors::Scan load_scan_keeping_non_finite(const io::Dataset& ds, std::size_t i) {
  sensors::Scan s;
  const std::string path = ds.scan_path(i);
  s.index = ds.scans.at(i).index;
  s.stamp = ds.scans[i].stamp;
  io::PlyReadOptions o;
  o.elements = {"vertex"};
  const io::PlyFile f = io::read_ply(path, o);
  const io::PlyElement* v = f.find("vertex");
  if (!v) throw InputError(path, InputError::field("vertex"), "no element 'vertex': expected the points there");
  io::CloudFieldConfig c;
  c.drop_non_finite = false;
  s.cloud = io::table_to_cloud(v->scalars, path, c);
  s.frame = "lidar";
  return s;
}

}  // namespace

RunSummary run_odometry(const io::Dataset& ds, const OdometryRunConfig& cfg, const RunOptions& opt,
                        const RunCallbacks& cb) {
  Stopwatch total;
  RunSummary sum;
  const Eigen::Isometry3d T_body_lidar = ds.info.lidar.T_body_lidar.isometry();
  const std::string imu_csv = (std::filesystem::path(ds.dir) / "imu.csv").string();
  const sensors::ImuNoise noise = noise_of(ds.info);

  std::optional<LidarOdometry> lio;
  std::optional<ExternalOdometry> ext;
  if (opt.external_tum.empty()) {
    if (ds.imu.empty())
      throw InputError(imu_csv, "",
                       "the built-in LiDAR-inertial odometry needs IMU samples, but the dataset has none "
                       "(imu.csv missing or empty); give external odometry with --odometry-tum FILE");
    lio.emplace(cfg.odometry, T_body_lidar, ds.imu, noise, &ds.attitude);
    sum.mode = "lidar-inertial";
  } else {
    ext.emplace(io::read_tum(opt.external_tum), opt.external_tum, cfg.external, cfg.odometry.keyframes,
                cfg.odometry.scan, cfg.odometry.deskew, T_body_lidar, ds.imu, noise, cfg.odometry.preintegration);
    sum.mode = "external " + opt.external_tum;
  }
  std::optional<LocalMapBuilder> maps;
  if (opt.local_maps) maps.emplace(cfg.local_maps);

  const std::size_t n = opt.max_scans > 0 ? std::min(opt.max_scans, ds.num_scans()) : ds.num_scans();
  Progress progress("odometry", n, opt.quiet);
  auto load = [&ds](std::size_t i) { return load_scan_keeping_non_finite(ds, i); };
  std::future<sensors::Scan> next;
  if (n > 0 && opt.prefetch) next = std::async(std::launch::async, load, 0);
  bool has_last = false;
  Eigen::Vector3d last_pos = Eigen::Vector3d::Zero();
  std::size_t skips_logged = 0;

  auto emit_map = [&](std::optional<LocalMap>&& m) {
    if (!m) return;
    ++sum.local_maps;
    if (cb.on_local_map) cb.on_local_map(std::move(*m));
  };
  // A scan joins its local map (filter, voxel grid, surfels when the map
  // closes) on a worker while the odometry registers the next scan; scans
  // join in order and maps are emitted in order, so the result is the same.
  std::future<std::optional<LocalMap>> joining;
  auto finish_joining = [&] {
    if (joining.valid()) emit_map(joining.get());
  };

  for (std::size_t i = 0; i < n; ++i) {
    sensors::Scan scan = opt.prefetch ? next.get() : load(i);
    if (opt.prefetch && i + 1 < n) next = std::async(std::launch::async, load, i + 1);
    ++sum.scans;
    ProcessedScan ps;
    try {
      ps = lio ? lio->process(std::move(scan)) : ext->process(std::move(scan));
    } catch (const InputError& e) {
      if (e.source() == "imu")
        throw InputError(imu_csv, e.where(), e.message() + " (while processing scan " + std::to_string(ds.scans[i].index) + ")");
      throw;
    }
    const ScanOdometry& o = ps.odom;
    sum.points_raw += o.points_raw;
    sum.points_non_finite += o.points_non_finite;
    sum.points_cropped += o.points_cropped;
    if (ps.skipped) {
      if (ps.reason == SkipReason::kEmpty) ++sum.skipped_empty;
      if (ps.reason == SkipReason::kOutsideImu) ++sum.skipped_outside_imu;
      if (ps.reason == SkipReason::kNoPose) ++sum.skipped_no_pose;
      if (skips_logged++ < kLoggedSkips)
        spdlog::warn("odometry: scan {} ({}) skipped: {}", o.index, ds.scan_path(i), ps.skip_reason);
      progress.update(i + 1);
      continue;
    }
    ++sum.processed;
    sum.points_time_outside += o.time_outside;
    sum.keyframes += o.keyframe ? 1 : 0;
    sum.registration_rejected += o.registration_rejected ? 1 : 0;
    sum.scan_seconds.push_back(o.seconds);
    if (has_last) sum.path_length_m += (o.T_odom_body.translation() - last_pos).norm();
    last_pos = o.T_odom_body.translation();
    has_last = true;
    if (cb.on_scan) cb.on_scan(o);
    if (maps) {
      finish_joining();
      joining = std::async(std::launch::async,
                           [&maps, index = o.index, stamp = o.stamp, T = o.T_odom_body,
                            points = std::move(ps.points_body), lidar = Eigen::Vector3d(T_body_lidar.translation())] {
                             return maps->add(index, stamp, T, points, lidar);
                           });
    }
    progress.update(i + 1);
  }
  if (maps) {
    finish_joining();
    emit_map(maps->finish());
    sum.local_maps_dropped = maps->dropped();
  }
  progress.finish();
  const std::size_t skipped = sum.skipped_empty + sum.skipped_outside_imu + sum.skipped_no_pose;
  if (skipped > kLoggedSkips)
    spdlog::warn("odometry: {} scans skipped in total ({} empty, {} outside the IMU span, {} without external pose)",
                 skipped, sum.skipped_empty, sum.skipped_outside_imu, sum.skipped_no_pose);
  if (sum.points_non_finite > 0)
    spdlog::info("odometry: dropped {} non-finite points", sum.points_non_finite);
  sum.seconds = total.seconds();
  sum.median_scan_ms = 1e3 * median(sum.scan_seconds);
  sum.scans_per_second = sum.seconds > 0.0 ? static_cast<double>(sum.processed) / sum.seconds : 0.0;
  return sum;
}

}  // namespace georeg::odometry
