#pragma once
// Ouster sensor metadata (the JSON the sensor / ouster-sdk writes) and the
// documented beam model (Ouster firmware user manual, "Lidar Range to XYZ").
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace georeg::sim {

/// Beam geometry of an Ouster sensor.
struct OusterBeams {
  std::vector<double> altitude_deg;  ///< per ring (beam), from beam_altitude_angles
  std::vector<double> azimuth_deg;   ///< per ring, from beam_azimuth_angles
  double lidar_origin_to_beam_origin_mm = 0.0;
  /// Ouster "lidar" frame → "sensor" frame (lidar_to_sensor_transform, translation in metres).
  Eigen::Isometry3d lidar_to_sensor = Eigen::Isometry3d::Identity();
  int columns = 1024;                ///< columns per frame (lidar_mode "1024x10")
  double rate_hz = 10.0;             ///< frame rate (lidar_mode)
  std::string product;               ///< prod_line, e.g. "OS-0-128"
  std::string source;                ///< file it came from

  int rings() const { return static_cast<int>(altitude_deg.size()); }
};

/// Reads an Ouster metadata JSON with io::read_ouster_beam_intrinsics (legacy flat layout as in
/// OS-0-128-U1_v2.3.0_1024x10.json, or the newer nested "beam_intrinsics" /
/// "lidar_intrinsics" / "config_params" layout). Throws InputError naming the
/// file and the missing / malformed field.
OusterBeams load_ouster_metadata(const std::string& json_path);

/// Ouster beam model in the Ouster lidar frame. Column j's encoder angle is
/// θ_e = 2π(1 − j/columns); ring i points along azimuth θ_e − 2π·azimuth_deg[i]/360
/// at elevation altitude_deg[i]; its beam origin is n·(cos θ_e, sin θ_e, 0)
/// with n = lidar_origin_to_beam_origin_mm, and the reported range r gives the
/// point beam_origin + (r − n)·direction.
double encoder_angle_rad(const OusterBeams& beams, int column);
Eigen::Vector3d beam_direction(const OusterBeams& beams, int column, int ring);  ///< unit, lidar frame
Eigen::Vector3d beam_origin(const OusterBeams& beams, int column);               ///< lidar frame [m]
/// XYZ of a return of reported range r [m] (Ouster's formula), lidar frame.
Eigen::Vector3d ouster_xyz(const OusterBeams& beams, int column, int ring, double range_m);

}  // namespace georeg::sim
