#include "georeg/io/ouster_scan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace georeg::io {
namespace {

constexpr double kOusterMmToM = 1e-3;
constexpr double kOusterNsToS = 1e-9;
constexpr double kOusterStandardGravity = 9.80665;  // the unit "g" of the IMU packet [m/s²]

double ouster_deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace

OusterXyzTable make_ouster_xyz_table(const OusterMetadata& meta) {
  const int H = meta.format.pixels_per_column, W = meta.format.columns_per_frame;
  OusterXyzTable t;
  t.rows = H;
  t.cols = W;
  t.direction.resize(static_cast<std::size_t>(H) * static_cast<std::size_t>(W));
  t.offset_m.resize(t.direction.size());
  const Eigen::Matrix3d R = meta.lidar_to_sensor_transform.topLeftCorner<3, 3>();
  const Eigen::Vector3d tr = meta.lidar_to_sensor_transform.topRightCorner<3, 1>() * kOusterMmToM;
  const double n = meta.lidar_origin_to_beam_origin_mm * kOusterMmToM;
  for (int u = 0; u < H; ++u) {
    const double theta_a = -ouster_deg_to_rad(meta.beam_azimuth_angles_deg[static_cast<std::size_t>(u)]);
    const double phi = ouster_deg_to_rad(meta.beam_altitude_angles_deg[static_cast<std::size_t>(u)]);
    for (int m = 0; m < W; ++m) {
      const double theta_e = 2.0 * std::numbers::pi * (1.0 - static_cast<double>(m) / W);
      // p_L = (r − n)·d + n·[cos θ_e, sin θ_e, 0]  =  r·d + (n·[cos θ_e, sin θ_e, 0] − n·d)
      const Eigen::Vector3d d(std::cos(theta_e + theta_a) * std::cos(phi), std::sin(theta_e + theta_a) * std::cos(phi),
                              std::sin(phi));
      const Eigen::Vector3d o = n * Eigen::Vector3d(std::cos(theta_e), std::sin(theta_e), 0.0) - n * d;
      const std::size_t i = static_cast<std::size_t>(u) * static_cast<std::size_t>(W) + static_cast<std::size_t>(m);
      t.direction[i] = R * d;  // lidar -> sensor frame
      t.offset_m[i] = R * o + tr;
    }
  }
  return t;
}

sensors::Scan ouster_frame_to_scan(const OusterFrame& f, const OusterXyzTable& xyz, const OusterScanConfig& cfg,
                                   OusterScanStats& stats) {
  const auto H = static_cast<std::size_t>(f.rows), W = static_cast<std::size_t>(f.cols);
  sensors::Scan scan;
  scan.frame = "ouster_sensor";
  std::uint64_t t0 = std::numeric_limits<std::uint64_t>::max();
  for (std::size_t m = 0; m < W; ++m)
    if (f.received[m]) t0 = std::min(t0, f.timestamp_ns[m]);
  if (t0 == std::numeric_limits<std::uint64_t>::max()) return scan;  // no valid column
  scan.stamp = static_cast<double>(t0) * kOusterNsToS;
  const std::vector<std::uint16_t>& channel = cfg.intensity == OusterIntensity::kSignal   ? f.signal
                                              : cfg.intensity == OusterIntensity::kNearIr ? f.near_ir
                                                                                          : f.reflectivity;
  auto& c = scan.cloud;
  c.reserve(H * W);
  c.time_s.reserve(H * W);
  c.ring.reserve(H * W);
  c.intensity.reserve(H * W);
  const double min_r = cfg.min_range_m;
  for (std::size_t u = 0; u < H; ++u) {
    for (std::size_t m = 0; m < W; ++m) {
      if (!f.received[m]) continue;
      const std::size_t i = u * W + m;
      if (f.range_mm[i] == 0) {
        ++stats.dropped_zero_range;
        continue;
      }
      const double r = static_cast<double>(f.range_mm[i]) * kOusterMmToM;
      if (r < min_r) {
        ++stats.dropped_min_range;
        continue;
      }
      c.xyz.push_back((r * xyz.direction[i] + xyz.offset_m[i]).cast<float>());
      // t0 is the minimum over the valid columns, so the difference is >= 0
      c.time_s.push_back(static_cast<float>(static_cast<double>(f.timestamp_ns[m] - t0) * kOusterNsToS));
      c.ring.push_back(static_cast<std::uint16_t>(u));
      c.intensity.push_back(static_cast<float>(channel[i]));
    }
  }
  stats.points += c.size();
  return scan;
}

Eigen::Isometry3d ouster_T_imu_sensor(const OusterMetadata& meta) {
  Eigen::Isometry3d T_sensor_imu = Eigen::Isometry3d::Identity();
  T_sensor_imu.linear() = meta.imu_to_sensor_transform.topLeftCorner<3, 3>();
  T_sensor_imu.translation() = meta.imu_to_sensor_transform.topRightCorner<3, 1>() * kOusterMmToM;
  return T_sensor_imu.inverse();
}

sensors::ImuSample ouster_imu_sample(const OusterImuPacket& p) {
  sensors::ImuSample s;
  s.t = static_cast<double>(p.gyro_ts_ns) * kOusterNsToS;
  s.accel = p.accel_g.cast<double>() * kOusterStandardGravity;
  s.gyro = p.gyro_deg_s.cast<double>() * (std::numbers::pi / 180.0);
  return s;
}

}  // namespace georeg::io
