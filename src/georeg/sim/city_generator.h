#pragma once
// Synthetic city: the MODEL side of the simulator (DESIGN.md §7). Streets,
// squares, parks and LoD2 buildings (flat, gabled, hipped and mono-pitch
// roofs; L and U shapes; courtyards as inner rings; closed blocks around a
// yard) on a DEM with gentle terrain, placed in EPSG:25832 near a real place.
// Everything here is in the world CRS (double). The TRUE world that the LiDAR
// sees is derived from it by build_world() (world.h) and differs from it.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "georeg/model/city_model.h"
#include "georeg/model/dem.h"

namespace georeg::sim {

/// Generator settings. Defaults: a mixed campus-like quarter of Bonn-Poppelsdorf.
struct CityConfig {
  std::string crs = "EPSG:25832";
  double center_e = 364600.0;   ///< easting of the city centre [m] (Bonn-Poppelsdorf)
  double center_n = 5621300.0;  ///< northing of the city centre [m]
  double size_x_m = 400.0;      ///< extent west-east [m]
  double size_y_m = 400.0;      ///< extent south-north [m]
  double origin_rounding_m = 100.0;  ///< map origin = lower-left corner rounded down to this [m]

  // Street grid (irregular: every block size and street width is drawn).
  double block_min_m = 45.0;            ///< shortest block side between street edges [m]
  double block_max_m = 95.0;            ///< longest block side [m]
  double street_width_min_m = 10.0;     ///< narrowest ordinary street (kerb to kerb + sidewalks) [m]
  double street_width_max_m = 20.0;     ///< widest ordinary street [m]
  double sidewalk_width_m = 2.5;        ///< sidewalk on each side of a street (inside its width) [m]
  int canyon_streets = 1;               ///< streets lined by tall closed blocks (GNSS street canyon)
  double canyon_width_m = 12.0;         ///< width of a canyon street [m]
  double canyon_height_min_m = 18.0;    ///< lowest building along a canyon street [m]

  // Block use (shares of all blocks; the rest are lots with detached buildings).
  double square_share = 0.08;      ///< paved open squares
  double park_share = 0.08;        ///< parks (grass and trees, see WorldConfig)
  double perimeter_share = 0.30;   ///< closed blocks of row buildings around a yard
  double courtyard_share = 0.10;   ///< one building with an inner courtyard (hole in roof and ground)

  // Buildings.
  double lot_fill_probability = 0.85;  ///< chance that a detached lot carries a building
  double lot_size_min_m = 16.0;        ///< smallest detached lot side [m]
  double lot_size_max_m = 34.0;        ///< largest detached lot side [m]
  double setback_max_m = 4.0;          ///< largest distance from the lot edge [m]
  double height_min_m = 4.0;           ///< lowest building (ridge or roof top) [m]
  double height_max_m = 40.0;          ///< highest building [m]
  double storey_height_m = 3.0;        ///< floor-to-floor height [m]
  double row_depth_min_m = 10.0;       ///< depth of row buildings in closed blocks [m]
  double row_depth_max_m = 14.0;
  double p_flat = 0.35;                ///< roof shape weights (rectangular buildings)
  double p_gabled = 0.30;
  double p_hipped = 0.20;
  double p_mono_pitch = 0.15;
  double p_l_shape = 0.15;             ///< detached footprint shape weights (L and U get flat roofs)
  double p_u_shape = 0.10;
  double roof_pitch_min_deg = 25.0;    ///< gabled / hipped roof pitch range [deg]
  double roof_pitch_max_deg = 45.0;
  double mono_pitch_min_deg = 8.0;     ///< mono-pitch roof pitch range [deg]
  double mono_pitch_max_deg = 18.0;
  double rotation_max_deg = 4.0;       ///< yaw jitter of detached buildings against the street grid [deg]

  // Terrain and DEM (the model DEM; the true ground is rougher, WorldConfig).
  double terrain_base_m = 62.0;        ///< mean normal height (DHHN2016) [m]
  double terrain_relief_m = 3.0;       ///< amplitude of the gentle terrain undulation [m]
  double terrain_wavelength_m = 400.0; ///< dominant wavelength of the terrain [m]
  double dem_cell_m = 1.0;             ///< DEM cell size [m] (NRW DGM1: 1 m)
  double dem_margin_m = 40.0;          ///< DEM extends this far beyond the city [m]
};

template <class V>
void describe(V& v, CityConfig& c) {
  v.field("crs", c.crs, "projected CRS of the city (world frame)");
  v.field("center_e", c.center_e, "easting of the city centre [m] (default: Bonn-Poppelsdorf)");
  v.field("center_n", c.center_n, "northing of the city centre [m]");
  v.field("size_x_m", c.size_x_m, "extent west-east [m]").range(50.0, 5000.0);
  v.field("size_y_m", c.size_y_m, "extent south-north [m]").range(50.0, 5000.0);
  v.field("origin_rounding_m", c.origin_rounding_m, "map origin = lower-left corner rounded down to this [m]")
      .range(1.0, 1.0e5);
  v.field("block_min_m", c.block_min_m, "shortest block side between streets [m]").range(10.0, 1000.0);
  v.field("block_max_m", c.block_max_m, "longest block side between streets [m]").range(10.0, 1000.0);
  v.field("street_width_min_m", c.street_width_min_m, "narrowest ordinary street incl. sidewalks [m]")
      .range(4.0, 100.0);
  v.field("street_width_max_m", c.street_width_max_m, "widest ordinary street incl. sidewalks [m]")
      .range(4.0, 100.0);
  v.field("sidewalk_width_m", c.sidewalk_width_m, "sidewalk on each side, inside the street width [m]")
      .range(0.0, 10.0);
  v.field("canyon_streets", c.canyon_streets, "number of street canyons (tall closed blocks on both sides)")
      .range(0, 100);
  v.field("canyon_width_m", c.canyon_width_m, "width of a canyon street [m]").range(4.0, 100.0);
  v.field("canyon_height_min_m", c.canyon_height_min_m, "lowest building along a canyon [m]")
      .range(4.0, 200.0);
  v.field("square_share", c.square_share, "share of blocks that are paved open squares").range(0.0, 1.0);
  v.field("park_share", c.park_share, "share of blocks that are parks").range(0.0, 1.0);
  v.field("perimeter_share", c.perimeter_share, "share of closed blocks of row buildings around a yard")
      .range(0.0, 1.0);
  v.field("courtyard_share", c.courtyard_share, "share of blocks with one courtyard building (inner ring)")
      .range(0.0, 1.0);
  v.field("lot_fill_probability", c.lot_fill_probability, "chance that a detached lot has a building")
      .range(0.0, 1.0);
  v.field("lot_size_min_m", c.lot_size_min_m, "smallest detached lot side [m]").range(6.0, 500.0);
  v.field("lot_size_max_m", c.lot_size_max_m, "largest detached lot side [m]").range(6.0, 500.0);
  v.field("setback_max_m", c.setback_max_m, "largest setback of a detached building from its lot edge [m]")
      .range(0.0, 50.0);
  v.field("height_min_m", c.height_min_m, "lowest building height [m]").range(2.0, 300.0);
  v.field("height_max_m", c.height_max_m, "highest building height [m]").range(2.0, 300.0);
  v.field("storey_height_m", c.storey_height_m, "floor-to-floor height [m]").range(2.0, 10.0);
  v.field("row_depth_min_m", c.row_depth_min_m, "smallest depth of row buildings [m]").range(4.0, 50.0);
  v.field("row_depth_max_m", c.row_depth_max_m, "largest depth of row buildings [m]").range(4.0, 50.0);
  v.field("p_flat", c.p_flat, "weight of flat roofs").range(0.0, 1.0e3);
  v.field("p_gabled", c.p_gabled, "weight of gabled roofs").range(0.0, 1.0e3);
  v.field("p_hipped", c.p_hipped, "weight of hipped roofs").range(0.0, 1.0e3);
  v.field("p_mono_pitch", c.p_mono_pitch, "weight of mono-pitch roofs").range(0.0, 1.0e3);
  v.field("p_l_shape", c.p_l_shape, "chance of an L-shaped detached building (flat roof)").range(0.0, 1.0);
  v.field("p_u_shape", c.p_u_shape, "chance of a U-shaped detached building (flat roof)").range(0.0, 1.0);
  v.field("roof_pitch_min_deg", c.roof_pitch_min_deg, "gabled/hipped roof pitch, lowest [deg]").range(5.0, 70.0);
  v.field("roof_pitch_max_deg", c.roof_pitch_max_deg, "gabled/hipped roof pitch, highest [deg]").range(5.0, 70.0);
  v.field("mono_pitch_min_deg", c.mono_pitch_min_deg, "mono-pitch roof pitch, lowest [deg]").range(1.0, 60.0);
  v.field("mono_pitch_max_deg", c.mono_pitch_max_deg, "mono-pitch roof pitch, highest [deg]").range(1.0, 60.0);
  v.field("rotation_max_deg", c.rotation_max_deg, "yaw jitter of detached buildings [deg]").range(0.0, 45.0);
  v.field("terrain_base_m", c.terrain_base_m, "mean terrain height [m]");
  v.field("terrain_relief_m", c.terrain_relief_m, "amplitude of the terrain undulation [m]").range(0.0, 100.0);
  v.field("terrain_wavelength_m", c.terrain_wavelength_m, "dominant terrain wavelength [m]").range(10.0, 1.0e5);
  v.field("dem_cell_m", c.dem_cell_m, "DEM cell size [m]").range(0.1, 100.0);
  v.field("dem_margin_m", c.dem_margin_m, "DEM margin beyond the city [m]").range(0.0, 1000.0);
}

/// Named presets: "campus" (default mix), "canyon" (dense, tall, two canyons),
/// "vegetation" (few buildings, many parks; pair with world_preset("vegetation")).
/// Throws std::invalid_argument listing the names for anything else.
CityConfig city_preset(const std::string& name);

enum class RoofShape : unsigned char { kFlat = 0, kGabled = 1, kHipped = 2, kMonoPitch = 3 };
const char* roof_shape_name(RoofShape r);

/// One building as generated (world CRS). Its LoD2 polygons are in City::lod2
/// with Polygon::building == id.
struct BuildingInfo {
  std::string id;
  RoofShape roof = RoofShape::kFlat;
  std::vector<std::vector<Eigen::Vector2d>> footprint;  ///< [0] outer ring (CCW), [1..] holes (CW)
  double ground_z = 0.0;   ///< height of the ground surface [m]
  double eave_z = 0.0;     ///< height of the eaves (top of the walls at the lowest roof edge) [m]
  double top_z = 0.0;      ///< highest point (ridge or flat roof) [m]
  int storeys = 1;
};

/// A straight street between two block rows (world CRS).
struct Street {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  ///< centre line end points
  double width_m = 10.0;      ///< full width incl. sidewalks
  double sidewalk_m = 2.5;    ///< sidewalk on each side
  bool canyon = false;        ///< lined by tall closed blocks
};

enum class BlockUse : unsigned char { kLots = 0, kPerimeter = 1, kCourtyard = 2, kSquare = 3, kPark = 4 };
const char* block_use_name(BlockUse u);

/// A block between streets (world CRS, axis-aligned).
struct Block {
  Eigen::AlignedBox2d box;
  BlockUse use = BlockUse::kLots;
};

/// A city: the model (LoD2 polygons + DEM) plus the layout the true world is
/// dressed from. All coordinates in the world CRS.
struct City {
  std::string crs = "EPSG:25832";
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< map frame origin in the world CRS
  Eigen::AlignedBox2d bounds;            ///< xy extent of the city (world)
  std::vector<model::Polygon> lod2;      ///< the MODEL: LoD2 Wall/Roof/Ground polygons
  model::Dem dem;                        ///< the model DEM (normal heights)
  std::vector<BuildingInfo> buildings;   ///< one per building (synthetic cities; real tiles: derived)
  std::vector<Street> streets;           ///< empty for real tiles
  std::vector<Block> blocks;             ///< empty for real tiles
  double storey_height_m = 3.0;
  std::uint64_t seed = 0;
  bool synthetic = true;
};

/// Generates a city. Deterministic for (config, seed).
/// Throws std::invalid_argument for an inconsistent config (min > max, ...).
City generate_city(const CityConfig& config, std::uint64_t seed);

/// The LoD2 polygons of one building: walls, roof and ground of its footprint
/// (flat roof for any footprint; gabled, hipped and mono-pitch roofs need a
/// rectangular footprint without holes: ridge along the longer side, the mono
/// pitch falls across the shorter side). Used by generate_city and by
/// build_world for buildings the model lacks. Polygons are oriented outward
/// (CityGML convention), gml:ids "<id>_<wall|roof|ground><n>".
/// Throws std::invalid_argument for a pitched roof on a non-rectangular footprint.
std::vector<model::Polygon> building_polygons(const BuildingInfo& b);

}  // namespace georeg::sim
