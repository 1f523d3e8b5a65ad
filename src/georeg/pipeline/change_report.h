#pragma once
// Model-vs-map change report (issue 8, item 2): for rescue teams whose city
// model may be outdated — where the georeferenced map stands above the model
// (new, raised or fallen-over structure, debris) and where the map sees well
// below the model (a building gone, collapsed or never built).
//
// On a grid of cell_m cells (map frame), against the model's 2D max-height
// map ([P] III-D):
//   above: at least min_points map points higher than dz over the highest
//          model height within wall_margin_m (so facade offsets, overhangs
//          and balconies of the real building around its LoD2 wall are not
//          news), and most of the points up there not labelled vegetation,
//          person or vehicle (a tree with some mislabelled leaves is no
//          building);
//   below: at least min_points map points whose ray from the sensor pierced
//          the model's roof: the sensor above the roof, the point dz or more
//          below it, and the ray crossing the roof height where the model has
//          its roof. A roof the UAV never saw from above (a flight below the
//          roofs, a look through a window) says nothing. Only cells the model
//          gives one height (max − min < dz: inside a roof or on flat ground).
// Cells with no model height (outside it) or too few map points say nothing.
// Flagged cells join into 8-connected regions per kind; regions smaller than
// min_area_m2 are dropped (counted). dz = min_height_change_m: LoD2 roofs are
// good to ±0.5–1 m, so 2 m by default.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "georeg/model/height_map.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::pipeline {

struct ChangeConfig {
  bool enabled = true;               ///< write changes.geojson
  double cell_m = 1.0;               ///< grid cell [m]
  double min_height_change_m = 2.0;  ///< dz [m]
  int min_points = 5;                ///< map points a cell needs to say anything
  double min_area_m2 = 8.0;          ///< smaller regions are dropped [m²]
  double wall_margin_m = 2.0;        ///< "above" compares with the model's highest point this close [m]
  bool skip_vegetation_and_movers = true;  ///< leave out points labelled vegetation, person, vehicle
  double min_structure_share = 0.5;  ///< of a cell's points above the model, the share not vegetation/movers
};
template <class V>
void describe(V& v, ChangeConfig& c) {
  v.field("enabled", c.enabled, "write changes.geojson (map vs model: structure above / missing below the model)");
  v.field("cell_m", c.cell_m, "grid cell of the comparison [m]").range(0.1, 20.0);
  v.field("min_height_change_m", c.min_height_change_m,
          "height difference that counts as a change [m] (LoD2 roofs are good to about ±0.5-1 m)")
      .range(0.1, 100.0);
  v.field("min_points", c.min_points, "map points a cell needs before it says anything").range(1, 100000);
  v.field("min_area_m2", c.min_area_m2, "regions smaller than this are dropped [m^2]").range(0.0, 1e6);
  v.field("wall_margin_m", c.wall_margin_m,
          "a map point is above the model only if higher than the model's highest point within this distance "
          "(facade offsets, overhangs, balconies) [m]")
      .range(0.0, 20.0);
  v.field("skip_vegetation_and_movers", c.skip_vegetation_and_movers,
          "leave out map points labelled vegetation, person or vehicle (not in a building model)");
  v.field("min_structure_share", c.min_structure_share,
          "a cell is above the model only if this share of its points above it are not vegetation / person / "
          "vehicle (a tree with a few mislabelled points is no new building)")
      .range(0.0, 1.0);
}

enum class ChangeKind { kAboveModel, kBelowModel };
const char* change_kind_name(ChangeKind k);  ///< "map_above_model", "map_below_model"

/// One region of changed cells (map frame).
struct ChangeRegion {
  ChangeKind kind = ChangeKind::kAboveModel;
  std::size_t cells = 0;
  double area_m2 = 0.0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double mean_dz_m = 0.0;        ///< map height − model height, mean over the cells (signed)
  double max_abs_dz_m = 0.0;     ///< largest |map − model| of a cell
  double mean_model_height_m = 0.0, mean_map_height_m = 0.0;  ///< map frame
  std::vector<Eigen::Vector2d> hull;  ///< convex hull of the cells' corners, counter-clockwise
};

struct ChangeStats {
  std::size_t cells_compared = 0;    ///< cells with model height and enough map points
  std::size_t cells_above = 0, cells_below = 0;
  std::size_t regions_dropped_small = 0;
  std::size_t points_skipped_by_label = 0;  ///< vegetation / person / vehicle points left out
  std::size_t roof_piercing_rays = 0;       ///< rays that passed through a model roof
};

/// The regions, largest first. `map`, `sensor_origins` (the LiDAR position
/// each map point was measured from, one per point; empty = no "below"
/// statements) and `heights` share one map frame.
std::vector<ChangeRegion> find_changes(const sensors::PointCloud& map,
                                       const std::vector<Eigen::Vector3f>& sensor_origins,
                                       const model::HeightMap& heights, const ChangeConfig& config,
                                       ChangeStats* stats = nullptr);

}  // namespace georeg::pipeline
