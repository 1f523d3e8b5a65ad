#pragma once
// world <-> map: map = world - origin (DESIGN.md §2). The origin is a double
// in the world CRS, so map coordinates stay small and floats keep mm.
#include <Eigen/Core>

#include <cmath>

namespace georeg::geo {

struct MapFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< map origin in the world CRS [m]

  Eigen::Vector3d to_map(const Eigen::Vector3d& world) const { return world - origin; }
  /// Single precision map coordinates (subtraction in double first).
  Eigen::Vector3f to_map_f(const Eigen::Vector3d& world) const { return (world - origin).cast<float>(); }
  Eigen::Vector3d to_world(const Eigen::Vector3d& map) const { return map + origin; }
  Eigen::Vector3d to_world(const Eigen::Vector3f& map) const { return map.cast<double>() + origin; }

  /// An origin near `world_point`: x and y rounded down to `step_m`, z rounded
  /// down to `step_m` as well (DESIGN.md §2: e.g. the lower-left corner rounded to 100 m).
  static MapFrame around(const Eigen::Vector3d& world_point, double step_m = 100.0) {
    MapFrame f;
    for (int i = 0; i < 3; ++i) f.origin[i] = std::floor(world_point[i] / step_m) * step_m;
    return f;
  }
};

}  // namespace georeg::geo
