#pragma once
// Ouster sensor metadata JSON (what the sensor's get_metadata / the SDK write
// beside a pcap): beam intrinsics, frame transforms and the packet data format.
// Two layouts are read: the legacy flat one (json_calibration_version 4,
// firmware 2.x: beam_altitude_angles, data_format, ... at the top level) and
// the nested one of newer SDKs (beam_intrinsics, lidar_data_format,
// config_params, sensor_info, lidar_intrinsics, imu_intrinsics).
//
// Validation: every field listed below must be present with its type; the
// beam tables must hold pixels_per_column finite numbers, the transforms 16;
// columns_per_frame must be divisible by columns_per_packet, the column window
// inside the frame. Each violation is an InputError naming the field.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace georeg::io {

/// Lidar UDP packet profiles this reader decodes.
enum class OusterLidarProfile {
  kLegacy,         ///< "LEGACY": 16-byte column header, 12-byte pixels, 4-byte column status
  kRng15Rfl8Nir8,  ///< "RNG15_RFL8_NIR8" (low data rate): 32-byte packet header/footer, 12-byte column header, 4-byte pixels
  kRng19Rfl8Sig16Nir16,  ///< "RNG19_RFL8_SIG16_NIR16" (single return): headers as RNG15_RFL8_NIR8, 12-byte pixels
};
const char* ouster_profile_name(OusterLidarProfile p);

/// `data_format` / `lidar_data_format`.
struct OusterDataFormat {
  int pixels_per_column = 0;    ///< H: beams (rows)
  int columns_per_packet = 0;   ///< columns in one lidar UDP packet
  int columns_per_frame = 0;    ///< W: measurement ids per revolution
  int column_window_first = 0;  ///< first measurement id the sensor sends (column_window[0])
  int column_window_last = 0;   ///< last one (column_window[1]); first > last: the window wraps
  std::vector<int> pixel_shift_by_row;  ///< destaggering shift per row [columns]
  OusterLidarProfile udp_profile_lidar = OusterLidarProfile::kLegacy;
  std::string udp_profile_imu = "LEGACY";

  /// True when measurement id m lies in the column window.
  bool in_window(int m) const;
  /// Number of measurement ids in the column window.
  int window_columns() const;
};

struct OusterMetadata {
  std::string source;          ///< file the metadata was read from (for error messages)
  std::string prod_line;       ///< e.g. "OS-0-128"
  std::string lidar_mode;      ///< e.g. "1024x10"
  double rate_hz = 0.0;        ///< revolutions per second, from lidar_mode
  int json_calibration_version = 0;  ///< 0 for the nested layout
  std::vector<double> beam_altitude_angles_deg;  ///< φ per row [deg]
  std::vector<double> beam_azimuth_angles_deg;   ///< azimuth offset per row [deg]
  double lidar_origin_to_beam_origin_mm = 0.0;   ///< n
  Eigen::Matrix4d lidar_to_sensor_transform = Eigen::Matrix4d::Identity();  ///< lidar -> sensor frame, translation [mm]
  Eigen::Matrix4d imu_to_sensor_transform = Eigen::Matrix4d::Identity();    ///< IMU -> sensor frame, translation [mm]
  OusterDataFormat format;
  int udp_port_lidar = 7502;
  int udp_port_imu = 7503;
};

/// The beam model alone (what a simulator needs, or a file without the packet
/// format): beam_altitude_angles and beam_azimuth_angles (as many as there
/// are beams, elevations within ±90°), lidar_origin_to_beam_origin_mm (≥ 0),
/// lidar_to_sensor_transform (rigid); lidar_mode and prod_line when present.
/// Either layout; data_format is not required.
struct OusterBeamIntrinsics {
  std::vector<double> beam_altitude_angles_deg;
  std::vector<double> beam_azimuth_angles_deg;
  double lidar_origin_to_beam_origin_mm = 0.0;
  Eigen::Matrix4d lidar_to_sensor_transform = Eigen::Matrix4d::Identity();  ///< translation [mm]
  std::string prod_line;   ///< "" when absent
  std::string lidar_mode;  ///< "" when absent
  int columns = 0;         ///< from lidar_mode, else data_format.columns_per_frame, else 0
  double rate_hz = 0.0;    ///< from lidar_mode, else 0
};
OusterBeamIntrinsics parse_ouster_beam_intrinsics(const std::string& json_text, const std::string& source);
OusterBeamIntrinsics read_ouster_beam_intrinsics(const std::string& path);

/// Parses metadata JSON text; `source` names it in errors.
OusterMetadata parse_ouster_metadata(const std::string& json_text, const std::string& source);
/// Reads and parses a metadata JSON file.
OusterMetadata read_ouster_metadata(const std::string& path);

}  // namespace georeg::io
