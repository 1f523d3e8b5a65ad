#pragma once
// The TRUE world the simulated sensors see (DESIGN.md §7: "the world is not
// the model"). Derived from a City's LoD2 model, it differs from it as
// reality does: walls offset per facade, roof overhangs and parapets,
// balconies and dormers, window openings into interiors (floors, partition
// walls), ground rougher than the DEM with kerbs, trees, people and cars
// (some moving), fences and poles, buildings missing from or added to the
// model. Every triangle carries a DESIGN.md §5 label. Map frame (world − origin), float.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "georeg/sensors/point_cloud.h"
#include "georeg/sim/city_generator.h"

namespace georeg::sim {

/// Settings of the true world. Every deviation can be switched off (0).
struct WorldConfig {
  // Buildings vs. LoD2.
  double wall_offset_min_m = 0.10;    ///< |offset| of a facade from its LoD2 plane, lowest [m]
  double wall_offset_max_m = 0.30;    ///< highest [m] (sign random per facade)
  double overhang_min_m = 0.3;        ///< eave/verge overhang of pitched roofs, lowest [m]
  double overhang_max_m = 0.8;        ///< highest [m]
  double parapet_probability = 0.6;   ///< flat roofs with a parapet
  double parapet_height_m = 0.6;      ///< parapet height above the flat roof [m]
  double balcony_probability = 0.3;   ///< facades (>= 2 storeys, >= 6 m wide) with balconies
  double balcony_depth_m = 1.3;       ///< balcony slab depth [m]
  double balcony_width_m = 3.0;       ///< balcony slab width [m]
  double dormer_probability = 0.3;    ///< pitched roof faces (>= 25 m^2) with dormers
  double window_probability = 0.8;    ///< facades with windows
  double window_width_m = 1.2;        ///< window opening width [m]
  double window_height_m = 1.4;       ///< window opening height [m]
  double window_sill_m = 0.9;         ///< sill above the storey floor [m]
  double window_spacing_m = 3.0;      ///< centre distance of windows along a facade [m]
  double wall_thickness_m = 0.35;     ///< depth of the window reveals [m]
  bool interiors = true;              ///< storey floors and partition walls behind windows
  double partition_spacing_m = 7.0;   ///< distance between interior partition walls [m]
  int removed_buildings = 0;          ///< model buildings demolished in the world (change detection)
  int added_buildings = 0;            ///< buildings in the world that the model lacks

  // Ground.
  double ground_cell_m = 0.5;         ///< cell of the true ground mesh [m]
  double ground_margin_m = 30.0;      ///< ground extends beyond the city bounds [m]
  double ground_roughness_m = 0.03;   ///< σ of small-scale ground noise [m]
  double ground_roughness_scale_m = 1.5;  ///< correlation length of that noise [m]
  double dem_error_m = 0.05;          ///< σ of smooth true-ground deviations from the DEM [m]
  double dem_error_scale_m = 40.0;    ///< correlation length of those deviations [m]
  double kerb_height_m = 0.12;        ///< sidewalks and blocks stand this much above the carriageway [m]

  // Clutter.
  double tree_density_per_ha = 25.0;  ///< trees per hectare of open, non-street ground
  double park_tree_density_per_ha = 120.0;  ///< trees per hectare in parks
  double street_tree_spacing_m = 18.0;      ///< spacing of trees along sidewalks (0 = none) [m]
  double tree_height_min_m = 5.0;
  double tree_height_max_m = 22.0;
  double bush_density_per_ha = 40.0;  ///< low bushes per hectare of open ground
  double people_per_ha = 20.0;        ///< people per hectare of sidewalks, squares and parks
  double moving_people_share = 0.5;   ///< share of people that walk
  double person_speed_mps = 1.3;
  double parked_car_spacing_m = 9.0;  ///< mean spacing of parked cars along kerbs (0 = none) [m]
  double parked_car_probability = 0.6;
  double moving_cars_per_km = 8.0;    ///< moving cars per km of street
  double car_speed_mps = 8.0;
  double pole_spacing_m = 25.0;       ///< street lamps / sign poles along sidewalks (0 = none) [m]
  double fence_probability = 0.3;     ///< lots and parks with a fence along their edge
};

template <class V>
void describe(V& v, WorldConfig& c) {
  v.field("wall_offset_min_m", c.wall_offset_min_m, "smallest |facade offset| from the LoD2 wall [m]").range(0.0, 5.0);
  v.field("wall_offset_max_m", c.wall_offset_max_m, "largest |facade offset| from the LoD2 wall [m]").range(0.0, 5.0);
  v.field("overhang_min_m", c.overhang_min_m, "pitched roof overhang, shortest [m]").range(0.0, 3.0);
  v.field("overhang_max_m", c.overhang_max_m, "pitched roof overhang, longest [m]").range(0.0, 3.0);
  v.field("parapet_probability", c.parapet_probability, "share of flat roofs with a parapet").range(0.0, 1.0);
  v.field("parapet_height_m", c.parapet_height_m, "parapet height [m]").range(0.0, 3.0);
  v.field("balcony_probability", c.balcony_probability, "share of facades with balconies").range(0.0, 1.0);
  v.field("balcony_depth_m", c.balcony_depth_m, "balcony depth [m]").range(0.1, 5.0);
  v.field("balcony_width_m", c.balcony_width_m, "balcony width [m]").range(0.5, 20.0);
  v.field("dormer_probability", c.dormer_probability, "share of pitched roof faces with dormers").range(0.0, 1.0);
  v.field("window_probability", c.window_probability, "share of facades with window openings").range(0.0, 1.0);
  v.field("window_width_m", c.window_width_m, "window opening width [m]").range(0.2, 10.0);
  v.field("window_height_m", c.window_height_m, "window opening height [m]").range(0.2, 10.0);
  v.field("window_sill_m", c.window_sill_m, "window sill above the storey floor [m]").range(0.0, 5.0);
  v.field("window_spacing_m", c.window_spacing_m, "centre distance of windows [m]").range(0.5, 50.0);
  v.field("wall_thickness_m", c.wall_thickness_m, "depth of the window reveals [m]").range(0.0, 2.0);
  v.field("interiors", c.interiors, "model storey floors and partition walls behind the windows");
  v.field("partition_spacing_m", c.partition_spacing_m, "distance between interior partition walls [m]")
      .range(1.0, 100.0);
  v.field("removed_buildings", c.removed_buildings, "model buildings missing in the world (demolished)")
      .range(0, 100000);
  v.field("added_buildings", c.added_buildings, "world buildings missing in the model (new)").range(0, 100000);
  v.field("ground_cell_m", c.ground_cell_m, "cell of the true ground mesh [m]").range(0.05, 20.0);
  v.field("ground_margin_m", c.ground_margin_m, "ground beyond the city bounds [m]").range(0.0, 2000.0);
  v.field("ground_roughness_m", c.ground_roughness_m, "sigma of small-scale ground roughness [m]").range(0.0, 2.0);
  v.field("ground_roughness_scale_m", c.ground_roughness_scale_m, "correlation length of the roughness [m]")
      .range(0.05, 100.0);
  v.field("dem_error_m", c.dem_error_m, "sigma of smooth deviations of the true ground from the DEM [m]")
      .range(0.0, 10.0);
  v.field("dem_error_scale_m", c.dem_error_scale_m, "correlation length of those deviations [m]")
      .range(1.0, 10000.0);
  v.field("kerb_height_m", c.kerb_height_m, "kerb height: sidewalks above the carriageway [m]").range(0.0, 1.0);
  v.field("tree_density_per_ha", c.tree_density_per_ha, "trees per hectare of open ground").range(0.0, 2000.0);
  v.field("park_tree_density_per_ha", c.park_tree_density_per_ha, "trees per hectare in parks").range(0.0, 2000.0);
  v.field("street_tree_spacing_m", c.street_tree_spacing_m, "spacing of street trees (0 = none) [m]")
      .range(0.0, 1000.0);
  v.field("tree_height_min_m", c.tree_height_min_m, "smallest tree height [m]").range(1.0, 100.0);
  v.field("tree_height_max_m", c.tree_height_max_m, "largest tree height [m]").range(1.0, 100.0);
  v.field("bush_density_per_ha", c.bush_density_per_ha, "bushes per hectare of open ground").range(0.0, 5000.0);
  v.field("people_per_ha", c.people_per_ha, "people per hectare of walkable ground").range(0.0, 5000.0);
  v.field("moving_people_share", c.moving_people_share, "share of people walking").range(0.0, 1.0);
  v.field("person_speed_mps", c.person_speed_mps, "walking speed [m/s]").range(0.0, 10.0);
  v.field("parked_car_spacing_m", c.parked_car_spacing_m, "parked car slot length along kerbs (0 = none) [m]")
      .range(0.0, 1000.0);
  v.field("parked_car_probability", c.parked_car_probability, "share of parking slots taken").range(0.0, 1.0);
  v.field("moving_cars_per_km", c.moving_cars_per_km, "moving cars per km of street").range(0.0, 1000.0);
  v.field("car_speed_mps", c.car_speed_mps, "speed of moving cars [m/s]").range(0.0, 50.0);
  v.field("pole_spacing_m", c.pole_spacing_m, "street lamp / pole spacing (0 = none) [m]").range(0.0, 1000.0);
  v.field("fence_probability", c.fence_probability, "share of lots and parks with a fence").range(0.0, 1.0);
}

/// Named presets: "campus" (defaults), "canyon", "vegetation" (dense trees
/// and bushes), "model" (the world equals the model: every deviation and all
/// clutter off; for tests and ablations). Throws std::invalid_argument otherwise.
WorldConfig world_preset(const std::string& name);

/// Indexed triangle mesh with one label per triangle (map frame).
struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<sensors::Label> labels;  ///< one per triangle

  std::size_t size() const { return triangles.size(); }
  /// Appends another mesh (vertex indices shifted).
  void append(const Mesh& other);
  /// Appends one triangle / a convex planar polygon (fan) with the given label.
  void add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, sensors::Label l);
  void add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                const Eigen::Vector3f& d, sensors::Label l);
  double area() const;
};

/// True ground as a regular height grid (map frame). The surface is the grid
/// split into two triangles per cell, (v00, v10, v11) and (v00, v11, v01),
/// exactly what the ray caster intersects.
struct TerrainGrid {
  double x0 = 0.0, y0 = 0.0;  ///< map position of vertex (0, 0) (south-west corner) [m]
  double cell = 1.0;          ///< [m]
  int nx = 0, ny = 0;         ///< vertices per row / column
  std::vector<float> z;       ///< ny·nx heights, row-major, row 0 = south
  float at(int ix, int iy) const {
    return z[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix)];
  }
  /// Height of the triangulated surface at map (x, y); clamped to the border outside.
  double height(double x, double y) const;
};

/// Something that moves: a prototype mesh (object frame: x forward, z up,
/// origin on the ground) carried along a ground path, back and forth.
struct MovingObject {
  int prototype = 0;                   ///< index into World::prototypes
  sensors::Label label = sensors::Label::kPerson;
  std::vector<Eigen::Vector3d> path;   ///< map frame poly-line on the ground (>= 2 points)
  double speed_mps = 1.0;
  double phase_m = 0.0;                ///< arc length at t = 0
};

/// What was changed against the model (for tests and the change-detection issue).
struct WorldStats {
  std::size_t facades = 0;
  std::vector<double> facade_offsets_m;      ///< signed offset of every facade (outward > 0)
  std::size_t windows = 0, balconies = 0, dormers = 0, overhang_edges = 0, parapets = 0;
  std::size_t interior_floors = 0, partitions = 0;
  std::size_t trees = 0, bushes = 0, people = 0, cars = 0, moving_people = 0, moving_cars = 0;
  std::size_t poles = 0, fence_segments = 0;
  std::vector<std::string> removed_building_ids;  ///< in the model, not in the world
  std::vector<std::string> added_building_ids;    ///< in the world, not in the model
  std::vector<model::Polygon> added_building_lod2;  ///< LoD2 of the added buildings (world CRS)
  std::vector<Eigen::Vector2d> removed_building_centres;  ///< mean footprint vertex, world CRS (change reports)
  std::vector<Eigen::Vector2d> added_building_centres;    ///< the same for the added buildings
  std::array<double, sensors::kNumLabels> area_m2{};  ///< static mesh + ground area per label
};

/// The true world. Map frame = world CRS − origin.
struct World {
  std::string crs;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::AlignedBox2d bounds;          ///< map-frame xy extent of the ground
  Mesh mesh;                           ///< static surfaces (buildings, interiors, trees, cars, fences, ...)
  TerrainGrid ground;                  ///< the true ground (label ground)
  std::vector<Mesh> prototypes;        ///< meshes of moving objects (object frame)
  std::vector<MovingObject> movers;
  WorldStats stats;

  /// T_map_object of mover i at absolute time t (heading along its path, z up).
  Eigen::Isometry3d mover_pose(std::size_t i, double t) const;
  /// True ground height at map (x, y).
  double ground_height(double x, double y) const { return ground.height(x, y); }
};

/// Builds the true world from a City (synthetic or from real tiles).
/// Deterministic for (city, config, seed). Throws std::invalid_argument for an
/// inconsistent config.
World build_world(const City& city, const WorldConfig& config, std::uint64_t seed);

}  // namespace georeg::sim
