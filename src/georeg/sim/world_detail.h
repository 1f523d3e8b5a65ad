#pragma once
// Internal pieces of build_world() (world.cpp): primitive shapes, the
// occupancy raster that clutter placement asks, and the steps of the build.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "georeg/sim/world.h"

namespace georeg::sim::detail {

// ---- primitive shapes (world_shapes.cpp) -----------------------------------
/// Box of half extents `half` centred at T's origin.
void add_box(Mesh& m, const Eigen::Isometry3d& T, const Eigen::Vector3d& half, sensors::Label l);
/// Vertical prism (cylinder approximation) standing on `base`, with a top cap.
void add_prism(Mesh& m, const Eigen::Vector3d& base, double radius, double height, int sides, sensors::Label l);
/// Icosahedron scaled to an ellipsoid with semi-axes `radii`, rotated by R, centred at c.
void add_blob(Mesh& m, const Eigen::Vector3d& c, const Eigen::Vector3d& radii, const Eigen::Matrix3d& R,
              sensors::Label l);
/// Appends src transformed by T.
void append_transformed(Mesh& dst, const Mesh& src, const Eigen::Isometry3d& T);
/// Person standing at the origin facing +x (object frame, z up), ~1.75 m.
Mesh person_mesh(double height_m);
/// Car standing at the origin facing +x.
Mesh car_mesh(double length_m, double width_m, double height_m);

// ---- occupancy raster (world.cpp) ------------------------------------------
enum Cell : std::uint8_t {
  kFree = 0,        ///< open ground (lots, yards, unknown)
  kBuilding = 1,    ///< under a building footprint (model or added)
  kCarriageway = 2,
  kSidewalk = 3,
  kPark = 4,
  kSquare = 5,
  kCorridor = 6,    ///< free corridor between buildings of a real tile (movers, parked cars; no kerbs)
};

struct Occupancy {
  double x0 = 0.0, y0 = 0.0, cell = 1.0;  ///< map frame, south-west corner
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> c;
  bool inside(double x, double y) const {
    return x >= x0 && y >= y0 && x < x0 + nx * cell && y < y0 + ny * cell;
  }
  std::uint8_t at(double x, double y) const {
    if (!inside(x, y)) return kBuilding;  // outside: never place anything
    return c[static_cast<std::size_t>(static_cast<int>((y - y0) / cell)) * static_cast<std::size_t>(nx) +
             static_cast<std::size_t>(static_cast<int>((x - x0) / cell))];
  }
  std::uint8_t& ref(int ix, int iy) { return c[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix)]; }
  /// True when no cell within radius r of (x, y) is a building.
  bool clear_of_buildings(double x, double y, double r) const;
  /// Marks the cells whose centre lies inside the polygon (outer ring + holes) as v.
  void fill_polygon(const std::vector<std::vector<Eigen::Vector2d>>& rings, std::uint8_t v);
};

/// A street in the map frame (synthetic, or a free corridor found in a real tile).
struct MapStreet {
  Eigen::Vector2d a, b;
  double width = 10.0, sidewalk = 0.0;
};

/// One model building (map frame), grouped from LoD2 polygons.
struct ModelBuilding {
  std::string id;
  std::vector<model::Polygon> polygons;  ///< map frame
};

// ---- steps ------------------------------------------------------------------
/// Turns model buildings into true building geometry (world_buildings.cpp).
void add_true_buildings(const std::vector<ModelBuilding>& buildings, double storey_height, const WorldConfig& cfg,
                        std::uint64_t seed, Mesh* mesh, WorldStats* stats);

/// True ground grid (world_ground.cpp).
TerrainGrid make_ground(const model::Dem& dem, const Eigen::Vector3d& origin, const Eigen::AlignedBox2d& bounds_map,
                        const Occupancy& occ, const WorldConfig& cfg, std::uint64_t seed);

/// Trees, bushes, people, cars, poles, fences (world_clutter.cpp).
void add_clutter(const City& city, const std::vector<MapStreet>& streets, const Occupancy& occ,
                 const WorldConfig& cfg, std::uint64_t seed, World* world);

/// Point in polygon (even-odd over all rings).
bool point_in_rings(const std::vector<std::vector<Eigen::Vector2d>>& rings, const Eigen::Vector2d& p);
/// Point in one ring (even-odd crossing test).
bool point_in_ring(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p);

}  // namespace georeg::sim::detail
