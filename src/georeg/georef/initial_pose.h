#pragma once
// Initial pose of a local map ([P] III-C): orientation from the attitude
// (IMU + magnetometer), horizontal position from GNSS interpolated at the
// local map's reference time, height from GNSS or from the model's height map
// ([P]: "in proximity to the ground, we initialize the height from the model's
// height map").
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "georeg/model/height_map.h"
#include "georeg/sensors/measurements.h"

namespace georeg::georef {

/// A GNSS fix already converted to the map frame (world CRS − origin) with the
/// antenna lever arm removed, i.e. the body position. Heights: normal heights
/// (the model's height system).
struct MapFix {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d var = Eigen::Vector3d::Ones();  ///< reported variance [m^2]
};

enum class HeightSource { kModel, kGnss };
constexpr auto enum_entries(HeightSource) {
  return std::array{std::pair{HeightSource::kModel, "model"}, std::pair{HeightSource::kGnss, "gnss"}};
}

struct InitialPoseConfig {
  double max_fix_gap_s = 2.0;       ///< interpolate only between fixes at most this far apart [s]
  double max_extrapolation_s = 1.0; ///< use the nearest fix if it is at most this far from t_ref [s]
  HeightSource height_source = HeightSource::kModel;
  int min_ground_points = 50;       ///< fewer ground points: fall back to the GNSS height
};
template <class V>
void describe(V& v, InitialPoseConfig& c) {
  v.field("max_fix_gap_s", c.max_fix_gap_s, "interpolate GNSS only between fixes at most this far apart [s]")
      .range(0.0, 3600.0);
  v.field("max_extrapolation_s", c.max_extrapolation_s,
          "else use the nearest fix when within this time of the reference stamp [s]")
      .range(0.0, 3600.0);
  v.field("height_source", c.height_source,
          "initial height: 'model' (ground points on the height map, [P] III-C) or 'gnss'");
  v.field("min_ground_points", c.min_ground_points,
          "minimum ground points for the model height; else GNSS height").range(1, 100000000);
}

/// Body position at t from fixes sorted by time; nullopt when no fix is usable
/// (drop-out), with the reason in *why.
std::optional<Eigen::Vector3d> interpolate_fix(const std::vector<MapFix>& fixes, double t,
                                               const InitialPoseConfig& config, std::string* why);

/// Attitude at t (slerp between the neighbouring samples; nearest at the ends).
std::optional<Eigen::Quaterniond> interpolate_attitude(const std::vector<sensors::AttitudeSample>& att,
                                                       double t, double max_gap_s);

/// Vertical shift that places the ground points (map frame, already at the
/// initial horizontal pose) onto the height map: median of h_map(p) − p.z.
/// nullopt when fewer than min_points ground points fall on filled cells.
std::optional<double> ground_height_offset(const model::HeightMap& map,
                                           const std::vector<Eigen::Vector3d>& ground_points_map,
                                           int min_points);

/// Rotation about z by yaw [rad].
Eigen::Matrix3d rot_z(double yaw);
/// Yaw of a rotation (z-y-x convention).
double yaw_of(const Eigen::Matrix3d& R);

}  // namespace georeg::georef
