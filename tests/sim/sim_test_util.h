#pragma once
// Small hand-made worlds and cities for the sim tests.
#include <Eigen/Core>

#include <string>

#include "georeg/sim/city_generator.h"
#include "georeg/sim/world.h"

namespace georeg::sim::test {

inline std::string shared(const std::string& rel) { return std::string(GEOREG_SHARED_DATA_DIR) + "/" + rel; }
inline std::string ouster_json() { return shared("lidar/OS-0-128-U1_v2.3.0_1024x10.json"); }

/// A flat ground grid z = z0 covering [-half, half]² (map frame).
inline TerrainGrid flat_ground(double half, double cell, float z0 = 0.0f) {
  TerrainGrid g;
  g.x0 = -half;
  g.y0 = -half;
  g.cell = cell;
  g.nx = g.ny = static_cast<int>(2.0 * half / cell) + 1;
  g.z.assign(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny), z0);
  return g;
}

/// A closed room: axis-aligned box [-a, a] x [-b, b] x [0, h] of walls (building)
/// and a ceiling (other) over a flat floor (ground grid at z = 0).
inline World room(double a, double b, double h) {
  World w;
  w.crs = "EPSG:25832";
  w.ground = flat_ground(std::max(a, b) + 2.0, 1.0);
  w.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(-a, -b), Eigen::Vector2d(a, b));
  using V = Eigen::Vector3f;
  const float fa = static_cast<float>(a), fb = static_cast<float>(b), fh = static_cast<float>(h);
  const auto B = sensors::Label::kBuilding;
  w.mesh.add_quad(V(fa, -fb, -1), V(fa, fb, -1), V(fa, fb, fh), V(fa, -fb, fh), B);
  w.mesh.add_quad(V(-fa, -fb, -1), V(-fa, fb, -1), V(-fa, fb, fh), V(-fa, -fb, fh), B);
  w.mesh.add_quad(V(-fa, fb, -1), V(fa, fb, -1), V(fa, fb, fh), V(-fa, fb, fh), B);
  w.mesh.add_quad(V(-fa, -fb, -1), V(fa, -fb, -1), V(fa, -fb, fh), V(-fa, -fb, fh), B);
  w.mesh.add_quad(V(-fa, -fb, fh), V(fa, -fb, fh), V(fa, fb, fh), V(-fa, fb, fh), sensors::Label::kOther);
  return w;
}

/// Distance of p to the nearest room surface (walls at ±a, ±b, floor 0, ceiling h).
inline double room_residual(const Eigen::Vector3d& p, double a, double b, double h) {
  return std::min({std::abs(std::abs(p.x()) - a), std::abs(std::abs(p.y()) - b), std::abs(p.z()), std::abs(p.z() - h)});
}

/// A City with one building from BuildingInfo (world CRS around 364600/5621300), flat DEM.
inline City single_building_city(RoofShape roof, double length, double width, double eave, double top,
                                 double dem_z = 60.0) {
  City c;
  c.crs = "EPSG:25832";
  const Eigen::Vector2d ctr(364650.0, 5621350.0);
  c.origin = Eigen::Vector3d(364600.0, 5621300.0, 0.0);
  c.bounds = Eigen::AlignedBox2d(ctr - Eigen::Vector2d(40, 40), ctr + Eigen::Vector2d(40, 40));
  c.dem.cell_x = c.dem.cell_y = 1.0;
  c.dem.x_min = c.bounds.min().x() - 50;
  c.dem.y_max = c.bounds.max().y() + 50;
  c.dem.cols = c.dem.rows = 180;
  c.dem.z.assign(180 * 180, static_cast<float>(dem_z));
  BuildingInfo b;
  b.id = "B0";
  b.roof = roof;
  const Eigen::Vector2d hx(0.5 * length, 0), hy(0, 0.5 * width);
  b.footprint = {{ctr - hx - hy, ctr + hx - hy, ctr + hx + hy, ctr - hx + hy}};
  b.ground_z = dem_z;
  b.eave_z = dem_z + eave;
  b.top_z = dem_z + top;
  b.storeys = static_cast<int>(eave / 3.0);
  c.lod2 = building_polygons(b);
  c.buildings = {b};
  c.storey_height_m = 3.0;
  c.synthetic = true;
  return c;
}

}  // namespace georeg::sim::test
