#pragma once
// Triangulation of planar polygons with holes ([P] III-A: "triangulate every
// polygon, holes included").
//
// The rings are projected onto the polygon's best-fit plane (Newell normal of
// the exterior ring) and triangulated with CGAL's constrained Delaunay
// triangulation; faces inside the domain (odd nesting level) are kept, so
// holes are respected. Zero-area triangles are dropped. Degenerate polygons
// (< 3 distinct vertices, zero area, rings CGAL rejects, e.g. intersecting
// constraints) yield no triangles and are counted. Non-planar polygons
// (max vertex distance to the plane > planarity_tolerance_m) are counted and
// triangulated anyway: the triangles keep the original 3D vertices.
#include <cstddef>
#include <vector>

#include "georeg/model/city_model.h"

namespace georeg::model {

struct TriangulationConfig {
  /// Max vertex distance to the best-fit plane before a polygon counts as non-planar [m].
  double planarity_tolerance_m = 0.05;
  /// Vertices closer than this (after projection) are merged [m].
  double merge_distance_m = 1e-6;
  /// Triangles with a smaller area are dropped [m^2].
  double min_triangle_area_m2 = 1e-10;
};

template <class V>
void describe(V& v, TriangulationConfig& c) {
  v.field("planarity_tolerance_m", c.planarity_tolerance_m,
          "max vertex distance to the best-fit plane before a polygon counts as non-planar [m]");
  v.field("merge_distance_m", c.merge_distance_m, "vertices closer than this are merged [m]");
  v.field("min_triangle_area_m2", c.min_triangle_area_m2, "triangles smaller than this are dropped [m^2]");
}

struct TriangulationStats {
  std::size_t polygons = 0;
  std::size_t triangles = 0;
  std::size_t degenerate = 0;     ///< skipped: < 3 distinct vertices or zero area
  std::size_t rejected = 0;       ///< skipped: CGAL rejected the rings (intersecting constraints)
  std::size_t non_planar = 0;     ///< triangulated anyway
  std::size_t zero_area_triangles_dropped = 0;
};

/// Triangulates one polygon; appends nothing for degenerate ones. Triangles
/// carry the polygon's type and are oriented like the exterior ring.
std::vector<Triangle> triangulate(const Polygon& polygon, TriangulationStats* stats = nullptr,
                                  const TriangulationConfig& config = {});

/// Triangulates every polygon of a model (in parallel; order of polygons kept).
std::vector<Triangle> triangulate(const std::vector<Polygon>& polygons, TriangulationStats* stats = nullptr,
                                  const TriangulationConfig& config = {});

}  // namespace georeg::model
