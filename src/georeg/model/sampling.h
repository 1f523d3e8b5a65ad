#pragma once
// Model point samples ([P] III-A): "subdivide the triangles until their area
// is at most 0.1 m², retain the triangle vertices; bi-linearly interpolate the
// DEM grid to 0.1 m² resolution and merge".
//
// Triangle subdivision: uniform n-fold subdivision (every edge cut into n equal
// parts, n² congruent sub-triangles of area A/n²), n the smallest integer with
// A/n² ≤ max_triangle_area_m2 and longest edge / n ≤ max_edge_m. For n = 2^k
// this is exactly k rounds of midpoint 4-splits; other n avoid oversampling.
// The vertices are the barycentric lattice points; they are deduplicated
// across triangles by a hash on coordinates quantised to dedup_quantum_m.
//
// DEM samples: a regular grid over the DEM extent whose cells have an area
// ≤ dem_cell_area_m2 (default 0.1 m², [P]: spacing √0.1 ≈ 0.316 m), heights
// interpolated bilinearly (Dem::height_at); NoData → no sample. Samples inside
// a building's ground-surface footprint are dropped by default: LiDAR sees the
// roof there, not the terrain below (drop_dem_under_footprints).
//
// Everything is streamed: samples are handed to a sink in the map frame
// (world − origin), nothing is held unless the sink holds it.
#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "georeg/model/city_model.h"

namespace georeg::model {

struct Dem;

struct SamplingConfig {
  /// [P] III-A: subdivide triangles until their area is at most this [m²].
  double max_triangle_area_m2 = 0.1;
  /// Also subdivide until the longest edge is at most this [m]; 0 disables.
  /// Not in [P]: keeps slivers (area ≤ 0.1 m² but metres long) from leaving
  /// metre-wide gaps between samples along their long edges.
  double max_edge_m = 1.0;
  /// [P] III-A: DEM interpolated to cells of this area [m²] (spacing = √area).
  double dem_cell_area_m2 = 0.1;
  /// Drop DEM samples inside building ground-surface footprints.
  bool drop_dem_under_footprints = true;
  /// Vertices closer than this (same quantised cell) count as one [m].
  double dedup_quantum_m = 1e-3;
  /// Refuse a triangle needing more than this many sub-triangles (n²); a
  /// larger one is a unit or coordinate error in the input (1e8 ≈ 10⁷ m² at 0.1 m²).
  double max_subtriangles = 1.0e8;
};

template <class V>
void describe(V& v, SamplingConfig& c) {
  v.field("max_triangle_area_m2", c.max_triangle_area_m2,
          "subdivide model triangles until their area is at most this [m^2] ([P] III-A: 0.1)")
      .range(1e-6, 1e6);
  v.field("max_edge_m", c.max_edge_m,
          "also subdivide until the longest edge is at most this [m] (not in [P]: slivers); 0 = off")
      .range(0.0, 1e6);
  v.field("dem_cell_area_m2", c.dem_cell_area_m2,
          "DEM interpolated to cells of this area [m^2] ([P] III-A: 0.1, spacing 0.316 m)")
      .range(1e-6, 1e6);
  v.field("drop_dem_under_footprints", c.drop_dem_under_footprints,
          "drop DEM samples inside building ground-surface footprints (LiDAR sees the roof there)");
  v.field("dedup_quantum_m", c.dedup_quantum_m, "vertex deduplication grid [m]").range(1e-9, 1.0);
  v.field("max_subtriangles", c.max_subtriangles,
          "refuse a triangle that needs more sub-triangles than this (coordinate/unit error)")
      .range(1.0, 1e12);
}

/// What a sample came from (the first five mirror SurfaceType).
enum class SampleSource : std::uint8_t {
  kWall = 0,
  kRoof = 1,
  kGround = 2,    ///< building ground surface
  kClosure = 3,
  kOther = 4,
  kTerrain = 5,   ///< DEM
  kAlsWall = 6,   ///< vertical line below an ALS roof edge
  kAlsRoof = 7,   ///< ALS roof point
};
inline constexpr int kNumSampleSources = 8;
const char* sample_source_name(SampleSource s);
inline SampleSource sample_source(SurfaceType t) { return static_cast<SampleSource>(static_cast<int>(t)); }

/// Receives samples in the map frame.
using SampleSink = std::function<void(const Eigen::Vector3d& p_map, SampleSource source)>;

struct SamplingStats {
  std::size_t triangles = 0;
  std::size_t subtriangles = 0;
  std::size_t triangle_samples = 0;     ///< emitted (deduplicated) triangle vertices
  std::size_t duplicates_removed = 0;
  std::size_t non_finite_triangles = 0; ///< skipped
  std::size_t dem_samples = 0;          ///< emitted DEM samples
  std::size_t dem_nodata = 0;           ///< grid points without DEM data
  std::size_t dem_under_footprint = 0;  ///< dropped under building footprints
  std::size_t samples_per_source[kNumSampleSources] = {};
};

/// Number of parts per edge so that area/n² ≤ max area and edge/n ≤ max edge.
int subdivision_parts(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const SamplingConfig& config);

/// Calls fn(p0, p1, p2) for each of the n² sub-triangles of the uniform
/// subdivision of (a, b, c) (orientation kept).
template <class F>
void for_each_subtriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, int n,
                          F&& fn) {
  const Eigen::Vector3d u = (b - a) / n, v = (c - a) / n;
  const auto p = [&](int i, int j) -> Eigen::Vector3d { return a + static_cast<double>(i) * u + static_cast<double>(j) * v; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      fn(p(i, j), p(i + 1, j), p(i, j + 1));
      if (i + j + 1 < n) fn(p(i + 1, j), p(i + 1, j + 1), p(i, j + 1));
    }
}

/// Calls fn(p) for each of the (n+1)(n+2)/2 lattice vertices of the uniform subdivision.
template <class F>
void for_each_subdivision_vertex(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                 int n, F&& fn) {
  const Eigen::Vector3d u = (b - a) / n, v = (c - a) / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i + j <= n; ++i) fn(Eigen::Vector3d(a + static_cast<double>(i) * u + static_cast<double>(j) * v));
}

/// Set of quantised 3D points (open addressing on 3 × int32 keys).
class VertexDeduplicator {
 public:
  explicit VertexDeduplicator(double quantum_m = 1e-3);
  /// True when p's quantised cell was not seen before (it is then recorded).
  bool insert(const Eigen::Vector3d& p);
  std::size_t size() const { return size_; }
  std::size_t memory_bytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  struct Slot {
    std::int32_t x, y, z;
    bool used;
  };
  void grow();
  double inv_q_;
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

/// [P] III-A: subdivides every triangle (world CRS) and streams its
/// deduplicated vertices to `sink` in the map frame (world − origin).
/// Triangles with non-finite vertices are skipped and counted; a triangle
/// needing more than max_subtriangles throws InputError.
void sample_triangles(std::span<const Triangle> triangles, const Eigen::Vector3d& origin,
                      const SamplingConfig& config, VertexDeduplicator& dedup, const SampleSink& sink,
                      SamplingStats* stats = nullptr);

/// The regular DEM sample grid in the map frame: nx × ny points at
/// (x0 + (i + ½)·dx, y0 + (j + ½)·dy), covering the DEM extent with cells of
/// area ≤ dem_cell_area_m2.
struct DemSampleGrid {
  double x0 = 0.0, y0 = 0.0, dx = 1.0, dy = 1.0;
  int nx = 0, ny = 0;
  double x(int i) const { return x0 + (i + 0.5) * dx; }
  double y(int j) const { return y0 + (j + 0.5) * dy; }
};
DemSampleGrid dem_sample_grid(const Dem& dem, const Eigen::Vector3d& origin, const SamplingConfig& config);

/// Bit mask on a DemSampleGrid: set where the sample point lies inside one of
/// the given polygons' xy projection (even-odd over all rings, holes respected).
class FootprintMask {
 public:
  FootprintMask() = default;
  FootprintMask(const DemSampleGrid& grid, const std::vector<const Polygon*>& polygons, const Eigen::Vector3d& origin);
  bool contains(int i, int j) const {
    return !bits_.empty() && bits_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i)];
  }
  std::size_t count() const;
  bool empty() const { return bits_.empty(); }

 private:
  int nx_ = 0;
  std::vector<std::uint8_t> bits_;
};

/// Streams DEM samples (map frame, SampleSource::kTerrain) on `grid`;
/// samples where `mask` is set are dropped (counted), NoData points are skipped (counted).
void sample_dem(const Dem& dem, const Eigen::Vector3d& origin, const DemSampleGrid& grid, const FootprintMask* mask,
                const SampleSink& sink, SamplingStats* stats = nullptr);

}  // namespace georeg::model
