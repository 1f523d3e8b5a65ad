#pragma once
// Plausibility score s_W of an aligned local map ([P] III-D, eqs. c_ray,
// c_hit, c_p, s_W), computed on the model's 2D max-height map only.
//
// For every voxel-filtered point p of every scan P of the local map W, a
// horizontal Bresenham ray runs in the height map from the scan's sensor
// origin o to p (and on by theta_m beyond p). Along it the ray height h_r is
// interpolated linearly between o and p. The first cell whose model height
// h_m exceeds h_r (+ intersection_margin_m) gives the model distance d_pm;
// d_p is the distance o → p, both discretised to cell centres projected on
// the ray. Nothing hit: d_pm = d_p.
//
//   c_ray(p) = min(d_pm / d_p, 1)                                 [P] eq. (1)
//   c_hit(p) = 1 if h_pm >= h_p - epsilon and |d_pm - d_p| < theta  [P] eq. (2), see below
//   c_p      = w c_ray + (1 - w) c_hit                            [P] eq. (3)
//   s_W      = mean over scans of the mean of c_p over the scan   [P] eq. (4)
//
// Our reading of the epsilon condition. [P] prints h_pm > h_p + epsilon, which
// would score a point measured ON the model's ground (h_pm ~ h_p) as a miss.
// [P]'s intent is "it is implausible to measure an intersection if there is no
// obstacle in the model map": we require the model to reach up to the point,
// h_pm >= h_p - epsilon, where h_pm is the highest model cell within theta of
// p along the ray (a wall point may fall into the cell just in front of the
// rasterised wall). A point on the model's ground or on a model wall is then
// a hit; a wall measured where the model has open field is not.
//
// Windows ([P]: "measuring further, e.g. through windows, is neither
// penalized nor encouraged"). A point that ends inside the model volume
// (h_pm > h_p + epsilon at its own cell) no deeper than window_depth_m behind
// the model surface the ray entered is an interior point seen through an
// opening: it is left out of the means (counted in `interior`), so it neither
// lowers nor raises s_W. Deeper penetration is scored by c_ray < 1, as is a
// measurement of open field where the model has a building.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <limits>
#include <vector>

#include "georeg/model/height_map.h"

namespace georeg::georef {

struct PlausibilityConfig {
  double w = 0.5;                    ///< weight of c_ray vs c_hit ([P] eq. 3, w in [0,1])
  double epsilon_m = 0.3;            ///< height tolerance of the hit test [m] ([P] eq. 2)
  double theta_m = 0.5;              ///< distance tolerance of the hit test [m] ([P] eq. 2)
  double voxel_m = 0.5;              ///< voxel filter of the scan points before scoring [m] ([P] III-D)
  double window_depth_m = 1.5;       ///< interior points up to this depth are left out [m]
  double intersection_margin_m = 0.0;  ///< h_m must exceed h_r by this to intersect [m] ([P]: 0)
  /// Points scored per scan: an even stride subsample of the voxel-filtered
  /// points (0 = all). s_W is a mean of per-scan means; ~1000 points estimate
  /// each to about ±0.01 (c_p has σ ≲ 0.4), and every hypothesis is scored on
  /// the same points, so their ranking is not affected by the subsample.
  int max_points_per_scan = 1000;
};
template <class V>
void describe(V& v, PlausibilityConfig& c) {
  v.field("w", c.w, "weight w of c_ray against c_hit ([P] III-D eq. c_p)").range(0.0, 1.0);
  v.field("epsilon_m", c.epsilon_m, "height tolerance epsilon of c_hit [m] ([P] III-D)").range(0.0, 100.0);
  v.field("theta_m", c.theta_m, "distance tolerance theta of c_hit [m] ([P] III-D)").range(0.0, 100.0);
  v.field("voxel_m", c.voxel_m, "voxel size of the scan filter before scoring [m]").range(0.01, 100.0);
  v.field("window_depth_m", c.window_depth_m,
          "points inside the model up to this depth (seen through windows) are left out [m]")
      .range(0.0, 100.0);
  v.field("intersection_margin_m", c.intersection_margin_m,
          "model must exceed the ray height by this to count as intersection [m] ([P]: 0)")
      .range(0.0, 100.0);
  v.field("max_points_per_scan", c.max_points_per_scan,
          "score at most this many voxel-filtered points per scan (even stride subsample; 0 = all)")
      .range(0, 100000000);
}

/// One scan of a local map: sensor origin and points, both in the local map's frame.
struct ScanRays {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> points;
};

/// The terms of one point.
struct PointScore {
  double c_ray = 1.0, c_hit = 0.0, c_p = 0.0;
  double d_p = 0.0, d_pm = 0.0;  ///< discretised distances [m]
  bool interior = false;         ///< seen through an opening: not scored
  bool outside_map = false;      ///< the point or its ray leaves the height map: not scored
};

/// Maximum model height per block of 2^shift × 2^shift height-map cells
/// (NaN when the block holds an empty cell or leaves the map). Lets the ray
/// traversal pass over blocks that lie wholly below the ray without reading
/// their cells; the scores are exactly those of the plain traversal.
struct HeightMapBlocks {
  int shift = 3;      ///< block = 8 x 8 cells
  int nbx = 0, nby = 0;
  std::vector<float> max;  ///< row-major, nbx × nby
  float at(int bx, int by) const {
    return bx >= 0 && by >= 0 && bx < nbx && by < nby ? max[static_cast<std::size_t>(by) * nbx + bx]
                                                       : std::numeric_limits<float>::quiet_NaN();
  }
};
HeightMapBlocks height_map_blocks(const model::HeightMap& map, int shift = 3);

/// Scores one ray o → p (map frame). `blocks` (of `map`) only speeds it up.
PointScore score_point(const model::HeightMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& p,
                       const PlausibilityConfig& config, const HeightMapBlocks* blocks = nullptr);

struct PlausibilityResult {
  double s_W = 0.0;          ///< [P] eq. (4); 0 when nothing could be scored
  double mean_c_ray = 0.0;   ///< over scored points
  double mean_c_hit = 0.0;
  std::size_t scans = 0;     ///< scans with at least one scored point
  std::size_t points = 0;    ///< scored points
  std::size_t interior = 0;  ///< left out as seen through openings
  std::size_t outside = 0;   ///< left out as outside the height map
};

/// Keeps one point per occupied voxel (the first, in input order), NaN dropped.
std::vector<Eigen::Vector3f> voxel_filter(const std::vector<Eigen::Vector3f>& points, double voxel_m);

/// The points of one scan as scored: voxel_filter(points, voxel_m), then an
/// even stride subsample down to max_points_per_scan (deterministic).
std::vector<Eigen::Vector3f> scoring_points(const std::vector<Eigen::Vector3f>& points,
                                            const PlausibilityConfig& config);

/// s_W of the local map placed by T_map_local. Scans should already be voxel
/// filtered (voxel_filter, once per local map: it does not depend on the pose).
/// point_stride > 1 scores only every point_stride-th point of each scan (a
/// cheaper estimate, for ranking many poses). Scans run in parallel; the sums
/// are added in scan order, so the result does not depend on the threads.
PlausibilityResult plausibility_score(const model::HeightMap& map, const std::vector<ScanRays>& scans,
                                      const Eigen::Isometry3d& T_map_local,
                                      const PlausibilityConfig& config, const HeightMapBlocks* blocks = nullptr,
                                      std::size_t point_stride = 1);

}  // namespace georeg::georef
