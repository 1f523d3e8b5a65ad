#include "georeg/filter/geometric_classifier.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>

#include "georeg/filter/local_ground.h"
#include "georeg/filter/segments.h"
#include "georeg/filter/voxel_features.h"

namespace georeg::filter {

using sensors::Label;

namespace {
enum VoxelRole : std::uint8_t { kNone = 0, kGroundPlane = 1, kBuildingPlane = 2 };
struct Plane {
  Eigen::Vector3f n, p;
  std::uint8_t role;
};
}  // namespace

std::vector<Label> classify_points(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& valid,
                                   const GeometricConfig& config, FilterStats* stats, std::size_t* out_of_range) {
  const std::size_t n = points.size();
  std::vector<Label> out(n, Label::kUnknown);
  std::size_t skipped = 0;
  const VoxelFeatures vf = compute_voxel_features(points, valid, config, &skipped);
  if (out_of_range) *out_of_range = skipped;
  const std::size_t nv = vf.voxels.size();
  std::vector<std::uint8_t> in_grid(n, 0);
  for (std::size_t i = 0; i < n; ++i) in_grid[i] = vf.point_voxel[i] != VoxelHash::kNone;

  // Height above the local ground of every point.
  const LocalGround ground(points, in_grid, config);
  std::vector<float> h(n, 0.f);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      if (in_grid[i]) h[i] = ground.height_above(points[i]);
  });

  // Points per voxel (counting sort, input order inside a voxel).
  std::vector<std::size_t> start(nv + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i)
    if (in_grid[i]) ++start[static_cast<std::size_t>(vf.point_voxel[i]) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (in_grid[i]) order[fill[static_cast<std::size_t>(vf.point_voxel[i])]++] = i;
  }

  // Segments of planar voxels and their building test.
  std::vector<VoxelExtent> extent(nv);
  for (std::size_t i = 0; i < n; ++i) {
    if (!in_grid[i]) continue;
    VoxelExtent& e = extent[static_cast<std::size_t>(vf.point_voxel[i])];
    e.box.extend(points[i]);
    e.top_above_ground_m = std::max(e.top_above_ground_m, h[i]);
  }
  const Segmentation seg = segment_planar_voxels(vf, extent, config);

  // Role of each voxel's plane.
  const float ground_h = static_cast<float>(config.ground_height_m);
  const float cos_ground = static_cast<float>(std::cos(config.ground_max_normal_angle_deg * std::numbers::pi / 180.0));
  std::vector<std::uint8_t> role(nv, kNone);
  std::size_t planar = 0, building_segments = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const Voxel& vx = vf.voxels[v];
    planar += vx.planar ? 1 : 0;
    if (!vx.planar) continue;
    const std::int32_t s = seg.voxel_segment[v];
    if (s >= 0 && seg.segments[static_cast<std::size_t>(s)].building)
      role[v] = kBuildingPlane;
    else if (vx.normal.z() >= cos_ground && ground.height_above(vx.mean) <= ground_h)
      role[v] = kGroundPlane;
  }
  for (const Segment& s : seg.segments) building_segments += s.building ? 1 : 0;

  // Per point: ground, building or clutter.
  const float snap = static_cast<float>(config.snap_distance_m);
  const float ground_always = static_cast<float>(config.ground_always_m);
  const int min_pts = config.min_neighbourhood_points;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 256), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<Plane> planes;
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      const Voxel& vx = vf.voxels[v];
      const bool sparse = vx.neighbourhood_points < min_pts;
      // Planes a point of this voxel may lie on: its own voxel's when that has
      // a role, else the neighbours' (edges, corners, feet of walls).
      planes.clear();
      if (role[v] == kNone)
        for_each_neighbour(vf, v, 1, [&](std::size_t j) {
          if (role[j] != kNone) planes.push_back({vf.voxels[j].normal, vf.voxels[j].mean, role[j]});
        });
      for (std::size_t k = start[v]; k < start[v + 1]; ++k) {
        const std::size_t i = order[k];
        const bool low = h[i] <= ground_h;
        std::uint8_t on = role[v];
        if (on == kNone)
          for (const Plane& pl : planes) {
            if (std::abs(pl.n.dot(points[i] - pl.p)) > snap) continue;
            on |= pl.role;
          }
        if (low && (sparse || (on & kGroundPlane) || h[i] <= ground_always))
          out[i] = Label::kGround;
        else if (on & kBuildingPlane)
          out[i] = Label::kBuilding;
        else
          out[i] = Label::kOther;
      }
    }
  });
  if (stats) {
    stats->voxels = nv;
    stats->planar_voxels = planar;
    stats->segments = seg.segments.size();
    stats->building_segments = building_segments;
  }
  return out;
}

}  // namespace georeg::filter
