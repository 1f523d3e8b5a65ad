#pragma once
// Where an auto route flies in a city read from files. A real tile (NRW:
// 1 km²) is far larger than one flight (166 s at 3 m/s ≈ 500 m of path), and
// a loop laid around the tile's centre mostly passes open ground. So the loop
// is laid in a square around the densest buildings, and a canyon scenario
// visits the street points whose sky the buildings block most (the places
// that give the GNSS its multipath, [P] III-C) — what synthetic cities get
// from their planned canyon streets.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "georeg/sim/city_generator.h"
#include "georeg/sim/raycaster.h"

namespace georeg::sim {

struct RouteFocusConfig {
  /// Side of the square the auto loop is laid in [m]. 166 s at 3 m/s fly
  /// ~500 m: a loop in 200 m (~350 m a lap) maps its buildings more than once;
  /// 400 m (the synthetic cities' size, dense throughout) put most of the NRW
  /// tile's loop over open fields (docs/results.md, NRW tile).
  double area_m = 200.0;
  double density_step_m = 20.0;     ///< step of the search for the densest square [m]
  double canyon_cell_m = 6.0;       ///< spacing of the candidate canyon points [m]
  int canyon_points = 3;            ///< canyon points the route visits (canyon scenarios)
  double canyon_separation_m = 40.0;  ///< smallest distance between two of them [m]
};
template <class V>
void describe(V& v, RouteFocusConfig& c) {
  v.field("area_m", c.area_m,
          "side of the square the auto route's loop is laid in, centred on the most built-up part of the tiles "
          "(largest building volume) [m]; larger than the tiles = around their centre")
      .range(50.0, 1.0e5);
  v.field("density_step_m", c.density_step_m, "step of the search for that square [m]").range(1.0, 1000.0);
  v.field("canyon_cell_m", c.canyon_cell_m,
          "visit_canyon_streets: spacing of the street points whose blocked sky is measured [m]")
      .range(0.5, 100.0);
  v.field("canyon_points", c.canyon_points,
          "visit_canyon_streets: how many of the most sky-blocked street points the loop passes").range(0, 64);
  v.field("canyon_separation_m", c.canyon_separation_m, "smallest distance between two canyon points [m]")
      .range(0.0, 1000.0);
}

/// Built volume (footprint area × height above its ground) of a building [m³].
double building_volume(const BuildingInfo& b);

/// The square of side `side_m` (world CRS; clamped into the city bounds, the
/// bounds themselves when they are smaller) holding the largest building
/// volume, building centres counted, searched every `step_m`.
Eigen::AlignedBox2d densest_building_area(const City& city, double side_m, double step_m);

struct CanyonPoint {
  Eigen::Vector2d xy_map = Eigen::Vector2d::Zero();  ///< map frame
  double blocked_fraction = 0.0;                     ///< sky blocked at flight height
};

/// Street points of `area_map` (map frame) for a canyon flight: every
/// `cell_m`, at `height_agl_m` above the true ground, open above (nothing but
/// ground below the flight height) and at least `clearance_m` from every
/// surface; ranked by the sky share the true world blocks there
/// (RayCaster::sky_view with the GNSS model's mask and ray count). Returns at
/// most `count`, most blocked first, `separation_m` apart, each blocking
/// more than `min_blocked_fraction`.
/// With `footprints` (outer rings, map frame) and max_building_distance_m > 0,
/// only points at most that far from a building count: the sky a tree crown
/// blocks in a park gives no street canyon.
std::vector<CanyonPoint> canyon_points(const RayCaster& caster, const Eigen::AlignedBox2d& area_map,
                                       double height_agl_m, double clearance_m, const RouteFocusConfig& config,
                                       double sky_elevation_mask_deg, int sky_rays, double min_blocked_fraction,
                                       const std::vector<std::vector<Eigen::Vector2d>>& footprints = {},
                                       double max_building_distance_m = 0.0);

/// Distance from p to the nearest of the polygons `rings` (0 inside one;
/// +inf without rings) [m].
double distance_to_footprints(const std::vector<std::vector<Eigen::Vector2d>>& rings, const Eigen::Vector2d& p);

}  // namespace georeg::sim
