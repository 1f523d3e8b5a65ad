#pragma once
// Ouster frame -> sensors::Scan in the Ouster sensor frame, with per-point time.
//
// XYZ (the Ouster sensor model, firmware user manual "Lidar Range to XYZ"):
// for pixel (row u, measurement id m) with range r [mm],
//   θ_e = 2π (1 − m / W)                      encoder angle of the column
//   θ_a = −2π beam_azimuth_angles[u] / 360     azimuth offset of the beam
//   φ   =  2π beam_altitude_angles[u] / 360    elevation of the beam
//   n   = lidar_origin_to_beam_origin_mm
//   x_L = (r − n) cos(θ_e + θ_a) cos φ + n cos θ_e
//   y_L = (r − n) sin(θ_e + θ_a) cos φ + n sin θ_e
//   z_L = (r − n) sin φ
// then p = lidar_to_sensor_transform · p_L, mm -> m. Range 0 = no return:
// dropped and counted. Columns the sensor did not mark valid give no points.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "georeg/io/ouster_metadata.h"
#include "georeg/io/ouster_packet.h"
#include "georeg/sensors/measurements.h"

namespace georeg::io {

/// Which pixel channel becomes PointCloud::intensity.
enum class OusterIntensity { kReflectivity, kSignal, kNearIr };
constexpr auto enum_entries(OusterIntensity) {
  return std::array{std::pair{OusterIntensity::kReflectivity, "reflectivity"},
                    std::pair{OusterIntensity::kSignal, "signal"},
                    std::pair{OusterIntensity::kNearIr, "near_ir"}};
}

struct OusterScanConfig {
  OusterIntensity intensity = OusterIntensity::kReflectivity;  ///< reflectivity exists in both profiles
  bool skip_incomplete_frames = true;  ///< drop frames missing a column of the column window
  double min_range_m = 0.0;            ///< returns closer than this are dropped (0: only range 0 = no return)
};
template <class V>
void describe(V& v, OusterScanConfig& c) {
  v.field("intensity", c.intensity,
          "pixel channel stored as point intensity: reflectivity (both profiles; calibrated), signal "
          "(LEGACY, RNG19_RFL8_SIG16_NIR16; photon counts) or near_ir");
  v.field("skip_incomplete_frames", c.skip_incomplete_frames,
          "drop frames in which a column of the column window is missing (partial first/last revolution)");
  v.field("min_range_m", c.min_range_m, "drop returns closer than this [m]; range 0 (no return) is always dropped")
      .range(0.0, 1000.0);
}

/// Per-pixel unit direction and offset, in the sensor frame: p = r·direction + offset (r in m).
struct OusterXyzTable {
  int rows = 0, cols = 0;
  std::vector<Eigen::Vector3d> direction;  ///< index u·W + m
  std::vector<Eigen::Vector3d> offset_m;   ///< index u·W + m [m]
};
OusterXyzTable make_ouster_xyz_table(const OusterMetadata& meta);

struct OusterScanStats {
  std::size_t points = 0;
  std::size_t dropped_zero_range = 0;  ///< pixels of valid columns without a return
  std::size_t dropped_min_range = 0;   ///< returns closer than min_range_m
};

/// Points of a frame in the sensor frame; stamp = earliest valid column
/// timestamp [s, sensor clock], time_s = column timestamp − stamp, ring = row u.
/// scan.frame = "ouster_sensor". Adds to `stats`.
sensors::Scan ouster_frame_to_scan(const OusterFrame& frame, const OusterXyzTable& xyz, const OusterScanConfig& cfg,
                                   OusterScanStats& stats);

/// The Ouster sensor frame in the IMU (body) frame [m]: inverse of imu_to_sensor_transform.
Eigen::Isometry3d ouster_T_imu_sensor(const OusterMetadata& meta);

/// An IMU packet as an ImuSample: t = gyroscope timestamp [s], accel g -> m/s², gyro deg/s -> rad/s.
sensors::ImuSample ouster_imu_sample(const OusterImuPacket& p);

}  // namespace georeg::io
