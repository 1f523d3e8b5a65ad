#include "georeg/sim/ouster_metadata.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "georeg/io/ouster_metadata.h"

namespace georeg::sim {

OusterBeams load_ouster_metadata(const std::string& path) {
  // The capture decoder's reader (io), beam model only: the simulator needs no packet format.
  const io::OusterBeamIntrinsics in = io::read_ouster_beam_intrinsics(path);
  OusterBeams b;
  b.source = path;
  b.altitude_deg = in.beam_altitude_angles_deg;
  b.azimuth_deg = in.beam_azimuth_angles_deg;
  b.lidar_origin_to_beam_origin_mm = in.lidar_origin_to_beam_origin_mm;
  b.lidar_to_sensor.linear() = in.lidar_to_sensor_transform.topLeftCorner<3, 3>();
  b.lidar_to_sensor.translation() = in.lidar_to_sensor_transform.topRightCorner<3, 1>() * 1e-3;  // mm -> m
  if (in.columns > 0) b.columns = in.columns;
  if (in.rate_hz > 0.0) b.rate_hz = in.rate_hz;
  b.product = in.prod_line;
  return b;
}

double encoder_angle_rad(const OusterBeams& beams, int column) {
  return 2.0 * std::numbers::pi * (1.0 - static_cast<double>(column) / beams.columns);
}

Eigen::Vector3d beam_direction(const OusterBeams& beams, int column, int ring) {
  const double theta_e = encoder_angle_rad(beams, column);
  const double theta_a = -2.0 * std::numbers::pi * beams.azimuth_deg[static_cast<std::size_t>(ring)] / 360.0;
  const double phi = 2.0 * std::numbers::pi * beams.altitude_deg[static_cast<std::size_t>(ring)] / 360.0;
  return {std::cos(theta_e + theta_a) * std::cos(phi), std::sin(theta_e + theta_a) * std::cos(phi), std::sin(phi)};
}

Eigen::Vector3d beam_origin(const OusterBeams& beams, int column) {
  const double theta_e = encoder_angle_rad(beams, column);
  const double n = beams.lidar_origin_to_beam_origin_mm * 1e-3;
  return {n * std::cos(theta_e), n * std::sin(theta_e), 0.0};
}

Eigen::Vector3d ouster_xyz(const OusterBeams& beams, int column, int ring, double range_m) {
  const double n = beams.lidar_origin_to_beam_origin_mm * 1e-3;
  return beam_origin(beams, column) + (range_m - n) * beam_direction(beams, column, ring);
}

}  // namespace georeg::sim
