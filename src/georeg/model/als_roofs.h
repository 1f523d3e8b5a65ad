#pragma once
// ALS roof fallback ([P] III-A): when there is no CityGML, or it is poor, take
// the airborne-laser-scanning points of the roof class, cluster them into
// roofs, build each roof's 2D α-shape (CGAL Alpha_shape_2) and sample vertical
// lines from the roof edge down to the DEM, plus the roof points themselves.
//
// Steps (all in the map frame):
// 1. clustering: points are binned into a 2D grid of cluster_cell_m; occupied
//    cells that touch (8-neighbourhood) form one roof (a grid flavour of
//    DBSCAN with eps = one cell, min_pts = 1); roofs with fewer than
//    min_cluster_points points are dropped (chimneys, misclassified points).
// 2. α-shape of the roof's (x, y) (REGULARIZED, α = alpha_m² in CGAL's squared
//    convention): its regular edges are the roof outline; its interior faces,
//    lifted to the points' heights, are the roof surface for the height map.
// 3. the outline is moved outwards by boundary_offset_spacing × the roof's
//    mean point spacing (1/√density): ALS points lie inside the roof, the
//    true edge lies on average about half a spacing beyond the outermost ones.
// 4. along every outline edge, every `spacing` metres, a vertical line of
//    samples from the edge height (interpolated between its two roof points)
//    down to the DEM, `spacing` apart (the model resolution); where the DEM
//    has no data the line is skipped and counted.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "georeg/model/city_model.h"
#include "georeg/model/sampling.h"

namespace georeg::model {

struct Dem;

struct AlsConfig {
  /// ASPRS classes taken as roof points (6 = building).
  std::vector<int> roof_classes{6};
  /// Grid cell of the roof clustering [m] (points in touching cells: one roof).
  double cluster_cell_m = 1.0;
  /// Roofs with fewer points are dropped.
  int min_cluster_points = 20;
  /// α-shape radius [m]; CGAL gets α = alpha_m². Concavities narrower than
  /// about 2·alpha_m are bridged; must exceed the largest gap between roof
  /// points (4–10 pts/m² → gaps < 1 m), else the roof gets holes.
  double alpha_m = 1.5;
  /// Outward offset of the outline in units of the roof's mean point spacing.
  double boundary_offset_spacing = 0.5;
  /// Walls lower than this (roof edge − DEM) are not sampled [m].
  double min_wall_height_m = 0.5;
  /// Vertical/along-edge sample spacing [m]; 0 = the model resolution √(sampling.dem_cell_area_m2).
  double spacing_m = 0.0;
  /// Emit the roof points themselves as samples ([P] III-A).
  bool keep_roof_points = true;
};

template <class V>
void describe(V& v, AlsConfig& c) {
  v.field("roof_classes", c.roof_classes, "ASPRS classes used as roof points ([P] III-A; 6 = building)");
  v.field("cluster_cell_m", c.cluster_cell_m, "grid cell for clustering roof points into roofs [m]").range(0.05, 100.0);
  v.field("min_cluster_points", c.min_cluster_points, "roofs with fewer points are dropped").range(3, 1000000);
  v.field("alpha_m", c.alpha_m,
          "2D alpha-shape radius [m] (CGAL alpha = alpha_m^2); larger than the biggest gap between roof points")
      .range(0.05, 1000.0);
  v.field("boundary_offset_spacing", c.boundary_offset_spacing,
          "outward shift of the roof outline in units of the mean point spacing 1/sqrt(density)")
      .range(0.0, 5.0);
  v.field("min_wall_height_m", c.min_wall_height_m, "walls lower than this (roof edge - DEM) are skipped [m]")
      .range(0.0, 1000.0);
  v.field("spacing_m", c.spacing_m,
          "vertical and along-edge wall sample spacing [m]; 0 = model resolution sqrt(sampling.dem_cell_area_m2)")
      .range(0.0, 100.0);
  v.field("keep_roof_points", c.keep_roof_points, "emit the ALS roof points themselves as model samples");
}

struct AlsStats {
  std::size_t points_read = 0;     ///< all points of the ALS files
  std::size_t roof_points = 0;     ///< of a roof class
  std::size_t non_finite = 0;      ///< skipped
  std::size_t roofs = 0;           ///< clusters kept
  std::size_t small_clusters = 0;  ///< clusters dropped (< min_cluster_points)
  std::size_t outline_edges = 0;
  std::size_t wall_lines = 0;
  std::size_t lines_without_dem = 0;  ///< skipped: no DEM height below the edge
  std::size_t low_walls = 0;          ///< skipped: lower than min_wall_height_m
  std::size_t wall_samples = 0;
  std::size_t roof_samples = 0;
};

/// Roof points (map frame) of the given classes: picks them out of a point
/// array and its class array (same length). NaN points are counted and dropped.
std::vector<Eigen::Vector3d> select_roof_points(const std::vector<Eigen::Vector3d>& xyz_world,
                                                const std::vector<std::uint8_t>& classification,
                                                const Eigen::Vector3d& origin, const AlsConfig& config,
                                                AlsStats* stats = nullptr);

/// One roof: the outline edges and the lifted α-shape triangles.
struct AlsRoof {
  std::size_t points = 0;
  std::vector<std::uint32_t> point_indices;  ///< into the roof point array
  double area_m2 = 0.0;                 ///< α-shape area (xy)
  double spacing_m = 0.0;               ///< mean point spacing 1/√density
  std::vector<Triangle> roof_triangles; ///< interior α-shape faces at the points' heights (map frame)
  /// Outline edges (map frame, already offset outwards) as roof-height endpoints.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> outline;
};

/// Steps 1–3: clusters the roof points and builds each roof's α-shape.
std::vector<AlsRoof> build_als_roofs(const std::vector<Eigen::Vector3d>& roof_points_map, const AlsConfig& config,
                                     AlsStats* stats = nullptr);

/// Step 4: streams wall lines (SampleSource::kAlsWall) and, with
/// keep_roof_points, the roof points (kAlsRoof) to `sink`; appends the wall
/// quads (two triangles each, edge height down to the DEM) to `wall_triangles`
/// for the height map. `dem` may be null (then no walls: every line counts as
/// without DEM). `spacing` is the sample spacing [m] used when config.spacing_m is 0.
void sample_als_walls(const std::vector<AlsRoof>& roofs, const std::vector<Eigen::Vector3d>& roof_points_map,
                      const Dem* dem, const Eigen::Vector3d& origin, const AlsConfig& config, double spacing,
                      const SampleSink& sink, std::vector<Triangle>* wall_triangles, AlsStats* stats = nullptr);

}  // namespace georeg::model
