#pragma once
// A City from real model tiles (CityGML / CityJSON LoD2, optional DEM files),
// so the true world and the LiDAR can be simulated around real buildings.
#include <string>
#include <vector>

#include "georeg/sim/city_generator.h"
#include "georeg/sim/route_focus.h"

namespace georeg::sim {

/// Settings for turning real tiles into a City.
struct ModelCityConfig {
  std::string crs_override;       ///< CRS to use instead of the files' srsName ("" = from the files)
  double dem_cell_m = 2.0;        ///< cell of a synthesised DEM [m]
  double dem_margin_m = 30.0;     ///< synthesised DEM extends this far beyond the buildings [m]
  double idw_power = 2.0;         ///< inverse-distance weighting exponent for the synthesised DEM
  int idw_neighbours = 8;         ///< buildings taken into account per DEM cell
  double origin_rounding_m = 100.0;  ///< map origin = lower-left corner rounded down to this [m]
  double storey_height_m = 3.0;   ///< assumed floor-to-floor height (interior floors, windows) [m]
  RouteFocusConfig route;         ///< where the auto route flies in the tiles
};

template <class V>
void describe(V& v, ModelCityConfig& c) {
  v.field("crs_override", c.crs_override, "CRS instead of the files' srsName/referenceSystem (empty: from files)");
  v.field("dem_cell_m", c.dem_cell_m, "cell size of a DEM synthesised from building ground heights [m]")
      .range(0.1, 100.0);
  v.field("dem_margin_m", c.dem_margin_m, "margin of the synthesised DEM beyond the buildings [m]")
      .range(0.0, 1000.0);
  v.field("idw_power", c.idw_power, "inverse distance weighting exponent of the synthesised DEM").range(0.5, 8.0);
  v.field("idw_neighbours", c.idw_neighbours, "nearest buildings per synthesised DEM cell").range(1, 64);
  v.field("origin_rounding_m", c.origin_rounding_m, "map origin = lower-left corner rounded down to this [m]")
      .range(1.0, 1.0e5);
  v.field("storey_height_m", c.storey_height_m, "assumed storey height of real buildings [m]").range(2.0, 10.0);
  v.section("route", c.route, "where the auto route flies in tiles larger than a flight");
}

/// Reads the model files (model::read_city_model: CityGML or CityJSON by
/// content) and DEM files (model::load_dem). Without DEM files a DEM is
/// synthesised consistent with the buildings' ground surfaces: each
/// building's ground height (its GroundSurface, else its lowest wall vertex)
/// is interpolated by inverse distance weighting. BuildingInfo entries are
/// derived (footprint = outer ring of the largest ground polygon, or the
/// convex hull of the wall bottoms; roof shape = flat when every roof polygon
/// is horizontal, else gabled). Throws InputError for unreadable files or
/// files in different CRSs, std::invalid_argument for an empty file list.
City city_from_model(const std::vector<std::string>& model_files, const std::vector<std::string>& dem_files,
                     const ModelCityConfig& config = {});

}  // namespace georeg::sim
