#include "georeg/filter/segments.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace georeg::filter {

namespace {
struct UnionFind {
  std::vector<std::int32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::int32_t find(std::int32_t x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void unite(std::int32_t a, std::int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent[static_cast<std::size_t>(a)] = b;  // the smaller index is the root: deterministic
  }
};
}  // namespace

Segmentation segment_planar_voxels(const VoxelFeatures& vf, const std::vector<VoxelExtent>& extent,
                                   const GeometricConfig& config) {
  const std::size_t nv = vf.voxels.size();
  const float cos_max = static_cast<float>(std::cos(config.segment_max_angle_deg * std::numbers::pi / 180.0));
  const float max_off = static_cast<float>(config.segment_max_offset_m);
  UnionFind uf(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Voxel& a = vf.voxels[v];
    if (!a.planar) continue;
    for_each_neighbour(vf, v, 1, [&](std::size_t j) {
      if (j <= v) return;  // each pair once
      const Voxel& b = vf.voxels[j];
      if (!b.planar) return;
      if (std::abs(a.normal.dot(b.normal)) < cos_max) return;
      const Eigen::Vector3f d = b.mean - a.mean;
      if (std::abs(a.normal.dot(d)) > max_off || std::abs(b.normal.dot(d)) > max_off) return;
      uf.unite(static_cast<std::int32_t>(v), static_cast<std::int32_t>(j));
    });
  }
  Segmentation s;
  std::vector<Moments> moments;
  s.voxel_segment.assign(nv, -1);
  std::vector<std::int32_t> root_segment(nv, -1);
  for (std::size_t v = 0; v < nv; ++v) {
    if (!vf.voxels[v].planar) continue;
    const auto root = static_cast<std::size_t>(uf.find(static_cast<std::int32_t>(v)));
    if (root_segment[root] < 0) {
      root_segment[root] = static_cast<std::int32_t>(s.segments.size());
      s.segments.emplace_back();
      moments.emplace_back();
    }
    const std::int32_t id = root_segment[root];
    s.voxel_segment[v] = id;
    Segment& seg = s.segments[static_cast<std::size_t>(id)];
    seg.voxels += 1;
    seg.points += vf.voxels[v].points;
    seg.box.extend(extent[v].box);
    seg.top_above_ground_m = std::max(seg.top_above_ground_m, extent[v].top_above_ground_m);
    moments[static_cast<std::size_t>(id)].add(vf.voxels[v].moments);
  }
  // Purity: share of the points around the segment (the union of its voxels'
  // 3x3x3 blocks) that lie in the segment itself. A wall or roof is bordered by
  // free space and its own edges; a planar facet inside a tree crown is
  // embedded among leaves.
  {
    std::vector<std::size_t> seg_start(s.segments.size() + 1, 0), seg_voxels(nv);
    for (std::size_t v = 0; v < nv; ++v)
      if (s.voxel_segment[v] >= 0) ++seg_start[static_cast<std::size_t>(s.voxel_segment[v]) + 1];
    for (std::size_t k = 0; k < s.segments.size(); ++k) seg_start[k + 1] += seg_start[k];
    std::vector<std::size_t> fill(seg_start.begin(), seg_start.end() - 1);
    for (std::size_t v = 0; v < nv; ++v)
      if (s.voxel_segment[v] >= 0) seg_voxels[fill[static_cast<std::size_t>(s.voxel_segment[v])]++] = v;
    std::vector<std::int32_t> stamp(nv, -1);
    for (std::size_t k = 0; k < s.segments.size(); ++k) {
      std::int64_t around = 0;
      for (std::size_t q = seg_start[k]; q < seg_start[k + 1]; ++q)
        for_each_neighbour(vf, seg_voxels[q], 1, [&](std::size_t j) {
          if (stamp[j] == static_cast<std::int32_t>(k)) return;
          stamp[j] = static_cast<std::int32_t>(k);
          around += vf.voxels[j].points;
        });
      s.segments[k].purity = around > 0 ? static_cast<float>(s.segments[k].points) / static_cast<float>(around) : 0.f;
    }
  }
  const float max_thick = static_cast<float>(config.building_max_thickness_m);
  for (std::size_t k = 0; k < s.segments.size(); ++k) {
    Segment& seg = s.segments[k];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(moments[k].covariance(), Eigen::EigenvaluesOnly);
    seg.thickness_m = static_cast<float>(std::sqrt(std::max(0.0, es.eigenvalues()(0))));
    const Eigen::Vector3f size = seg.box.sizes();
    seg.building = seg.points >= config.building_min_points &&
                   seg.top_above_ground_m >= static_cast<float>(config.building_min_top_m) &&
                   size.maxCoeff() >= static_cast<float>(config.building_min_extent_m) && seg.thickness_m <= max_thick &&
                   seg.purity >= static_cast<float>(config.building_min_purity);
  }
  return s;
}

}  // namespace georeg::filter
