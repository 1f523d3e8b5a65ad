#pragma once
// Configuration and statistics of the scan filter ([P] III-B "Scan
// Preparation": keep only ground and building points).
#include <array>
#include <cstddef>
#include <utility>

namespace georeg::filter {

/// Which classifier decides what is kept.
enum class FilterMode : unsigned char {
  kAuto = 0,       ///< per-point labels when the cloud has them, else geometric
  kLabels = 1,     ///< per-point labels only (a cloud without labels is an error)
  kGeometric = 2,  ///< geometric classifier, labels ignored even when present
};
constexpr auto enum_entries(FilterMode) {
  return std::array{std::pair{FilterMode::kAuto, "auto"}, std::pair{FilterMode::kLabels, "labels"},
                    std::pair{FilterMode::kGeometric, "geometric"}};
}
const char* mode_name(FilterMode m);

/// Thresholds of the geometric classifier (no labels). Distances in metres,
/// in a gravity-aligned frame (the `up` direction given to keep_mask()).
struct GeometricConfig {
  // Local neighbourhoods (voxel hash, DESIGN.md §3 filter).
  double voxel_size_m = 0.5;             ///< edge of the feature voxels
  int neighbourhood_voxels = 1;          ///< neighbourhood radius in voxels (1 = 3x3x3 block)
  int min_neighbourhood_points = 6;      ///< fewer points: no reliable normal (point is clutter)
  int min_voxel_points = 6;              ///< a non-planar block is retried on the voxel's own points when it has this many
  // Local planarity from the neighbourhood covariance, eigenvalues l0 <= l1 <= l2.
  double max_thickness_m = 0.08;         ///< sqrt(l0): plane thickness (range noise + surface roughness)
  double max_thickness_ratio = 0.2;      ///< sqrt(l0 / l1): flat relative to its width
  double min_width_ratio = 0.25;         ///< sqrt(l1 / l2): not a line (poles, trunks, wires)
  // Height above the local ground (coarse lowest-point grid).
  double ground_cell_m = 1.0;            ///< cell of the lowest-point grid
  double ground_window_m = 5.0;          ///< local ground = lowest point within this radius
  double ground_height_m = 0.35;         ///< ground points are at most this high above the local ground
  double ground_always_m = 0.1;          ///< ... and up to this height even without a plane (rough ground, foot of walls)
  double ground_max_slope = 0.08;        ///< terrain slope allowed inside the window (adds slope x distance)
  // Region growing of planar voxels into segments.
  double segment_max_angle_deg = 12.0;   ///< max angle between neighbouring voxel normals
  double segment_max_offset_m = 0.15;    ///< max distance of a neighbour's centroid from the voxel's plane
  // A segment is building when it is big and reaches high enough; small
  // isolated segments (people, cars, poles, fences) are dropped.
  double building_min_top_m = 2.6;       ///< segment top above the local ground
  double building_min_extent_m = 2.0;    ///< largest side of the segment's bounding box
  int building_min_points = 20;          ///< points in the segment
  double building_max_thickness_m = 0.15;  ///< sqrt(l0) of the whole segment: one plane, not a curved canopy
  double building_min_purity = 0.6;      ///< share of the points around the segment that are its own (not inside a crown)
  // Points of voxels without a clean plane (edges, corners, the foot of a
  // wall, kerbs) join a neighbouring building or ground plane they lie on.
  double snap_distance_m = 0.1;          ///< max distance from the neighbouring voxel's plane
  double ground_max_normal_angle_deg = 25.0;  ///< a ground plane's normal is at most this far from up
};
template <class V>
void describe(V& v, GeometricConfig& c) {
  v.field("voxel_size_m", c.voxel_size_m, "edge of the feature voxels [m]").range(0.05, 10.0);
  v.field("neighbourhood_voxels", c.neighbourhood_voxels,
          "neighbourhood radius in voxels for normals and planarity (1 = 3x3x3 block)").range(0, 3);
  v.field("min_neighbourhood_points", c.min_neighbourhood_points,
          "minimum points in a neighbourhood for a normal; sparser points are clutter").range(3, 100000);
  v.field("min_voxel_points", c.min_voxel_points,
          "a voxel whose block is not planar (edge, corner) is tested on its own points when it has at least this many")
      .range(3, 100000);
  v.field("max_thickness_m", c.max_thickness_m, "planar: sqrt(l0) of the neighbourhood covariance at most this [m]")
      .range(0.0, 10.0);
  v.field("max_thickness_ratio", c.max_thickness_ratio, "planar: sqrt(l0/l1) at most this (flat relative to its width)")
      .range(0.0, 1.0);
  v.field("min_width_ratio", c.min_width_ratio, "planar: sqrt(l1/l2) at least this (not a pole, trunk or wire)")
      .range(0.0, 1.0);
  v.field("ground_cell_m", c.ground_cell_m, "cell of the lowest-point ground grid [m]").range(0.05, 100.0);
  v.field("ground_window_m", c.ground_window_m,
          "local ground = lowest point within this horizontal radius [m] (larger than half a car or tree crown)")
      .range(0.0, 1000.0);
  v.field("ground_height_m", c.ground_height_m,
          "ground points are at most this high above the local ground (and lie on a near-horizontal plane) [m]")
      .range(0.0, 100.0);
  v.field("ground_always_m", c.ground_always_m,
          "points at most this high above the local ground are ground even without a near-horizontal plane "
          "(rough ground, kerbs, the foot of walls) [m]")
      .range(0.0, 100.0);
  v.field("ground_max_slope", c.ground_max_slope,
          "terrain slope tolerated inside the ground window (height tolerance grows by slope x distance)")
      .range(0.0, 10.0);
  v.field("segment_max_angle_deg", c.segment_max_angle_deg,
          "region growing: max angle between the normals of neighbouring planar voxels [deg]").range(0.0, 90.0);
  v.field("segment_max_offset_m", c.segment_max_offset_m,
          "region growing: max distance of a neighbour's centroid from the voxel's plane [m]").range(0.0, 10.0);
  v.field("building_min_top_m", c.building_min_top_m,
          "building segment: its top is at least this high above the local ground [m] (cars, people, fences are lower)")
      .range(0.0, 1000.0);
  v.field("building_min_extent_m", c.building_min_extent_m,
          "building segment: largest side of its bounding box at least this [m]").range(0.0, 1000.0);
  v.field("building_min_points", c.building_min_points, "building segment: at least this many points")
      .range(1, 100000000);
  v.field("building_max_thickness_m", c.building_max_thickness_m,
          "building segment: sqrt(l0) of all its points at most this [m] (one plane; tree crowns grow curved "
          "segments from facet to facet)")
      .range(0.0, 100.0);
  v.field("building_min_purity", c.building_min_purity,
          "building segment: at least this share of the points in the 3x3x3 blocks around its voxels are its own "
          "(walls and roofs border free space; a flat facet in a tree crown is embedded among leaves)")
      .range(0.0, 1.0);
  v.field("snap_distance_m", c.snap_distance_m,
          "a point without a clean plane of its own (edge, corner, foot of a wall, kerb) joins a neighbouring "
          "building or ground plane within this distance [m]")
      .range(0.0, 10.0);
  v.field("ground_max_normal_angle_deg", c.ground_max_normal_angle_deg,
          "ground planes: normal at most this far from up [deg] (terrain slope, ramps)")
      .range(0.0, 90.0);
}

/// Scan filter ([P] III-B): keep ground and building points.
struct FilterConfig {
  FilterMode mode = FilterMode::kAuto;  ///< see FilterMode
  bool keep_ground = true;              ///< keep ground points ([P] III-B)
  bool keep_building = true;            ///< keep building points ([P] III-B)
  GeometricConfig geometric;            ///< classifier used without labels
};
template <class V>
void describe(V& v, FilterConfig& c) {
  v.field("mode", c.mode,
          "auto: per-point labels when present, else geometric; labels: labels only; geometric: ignore labels");
  v.field("keep_ground", c.keep_ground, "keep ground points ([P] III-B)");
  v.field("keep_building", c.keep_building, "keep building points ([P] III-B)");
  v.section("geometric", c.geometric, "geometric classifier for clouds without labels");
}

/// What one filter call did.
struct FilterStats {
  FilterMode mode_used = FilterMode::kAuto;  ///< kLabels or kGeometric after resolving kAuto
  std::size_t input_points = 0;
  std::size_t non_finite = 0;        ///< dropped: a coordinate is NaN or inf
  std::size_t out_of_range = 0;      ///< dropped (geometric): beyond +-2^20 voxels of the frame origin
  std::size_t kept = 0;
  std::size_t ground = 0;            ///< classified (or labelled) ground
  std::size_t building = 0;          ///< classified (or labelled) building
  std::size_t clutter = 0;           ///< everything else among the finite points
  // Geometric classifier only.
  std::size_t voxels = 0;            ///< occupied feature voxels
  std::size_t planar_voxels = 0;
  std::size_t segments = 0;          ///< planar segments after region growing
  std::size_t building_segments = 0;
};

}  // namespace georeg::filter
