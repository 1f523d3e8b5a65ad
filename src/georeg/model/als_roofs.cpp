#include "georeg/model/als_roofs.h"

#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "georeg/model/dem.h"

namespace georeg::model {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vbi = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Vb = CGAL::Alpha_shape_vertex_base_2<K, Vbi>;
using Fb = CGAL::Alpha_shape_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
using AlphaShape = CGAL::Alpha_shape_2<Delaunay>;

std::uint64_t cell_key(std::int64_t cx, std::int64_t cy) {
  return (static_cast<std::uint64_t>(cx + (std::int64_t{1} << 31)) << 32) |
         static_cast<std::uint64_t>(cy + (std::int64_t{1} << 31));
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // smallest id is the root: deterministic
  }
};

/// Step 1: clusters of point indices (deterministic order).
std::vector<std::vector<std::uint32_t>> cluster_points(const std::vector<Eigen::Vector3d>& pts, double cell) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(pts.size());
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    const auto cx = static_cast<std::int64_t>(std::floor(pts[i].x() / cell));
    const auto cy = static_cast<std::int64_t>(std::floor(pts[i].y() / cell));
    keyed[i] = {cell_key(cx, cy), i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::unordered_map<std::uint64_t, std::uint32_t> cell_id;
  std::vector<std::uint64_t> cells;
  for (const auto& [k, i] : keyed)
    if (cells.empty() || cells.back() != k) {
      cell_id.emplace(k, static_cast<std::uint32_t>(cells.size()));
      cells.push_back(k);
    }
  UnionFind uf(cells.size());
  for (std::uint32_t c = 0; c < cells.size(); ++c) {
    const std::int64_t cx = static_cast<std::int64_t>(cells[c] >> 32) - (std::int64_t{1} << 31);
    const std::int64_t cy = static_cast<std::int64_t>(cells[c] & 0xffffffffull) - (std::int64_t{1} << 31);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = cell_id.find(cell_key(cx + dx, cy + dy));
        if (it != cell_id.end()) uf.unite(c, it->second);
      }
  }
  std::vector<std::vector<std::uint32_t>> clusters;
  std::unordered_map<std::uint32_t, std::uint32_t> cluster_of_root;
  std::size_t c = 0;
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    while (cells[c] != keyed[k].first) ++c;
    const std::uint32_t root = uf.find(static_cast<std::uint32_t>(c));
    auto [it, fresh] = cluster_of_root.emplace(root, static_cast<std::uint32_t>(clusters.size()));
    if (fresh) clusters.emplace_back();
    clusters[it->second].push_back(keyed[k].second);
  }
  for (auto& cl : clusters) std::sort(cl.begin(), cl.end());
  return clusters;
}

/// Steps 2–3 for one cluster.
AlsRoof alpha_shape_roof(const std::vector<Eigen::Vector3d>& pts, const std::vector<std::uint32_t>& idx,
                         const AlsConfig& config) {
  AlsRoof roof;
  roof.points = idx.size();
  roof.point_indices = idx;
  std::vector<std::pair<K::Point_2, std::uint32_t>> input;
  input.reserve(idx.size());
  for (std::uint32_t i : idx) input.emplace_back(K::Point_2(pts[i].x(), pts[i].y()), i);
  Delaunay dt;
  dt.insert(input.begin(), input.end());
  AlphaShape shape(dt, K::FT(config.alpha_m * config.alpha_m), AlphaShape::REGULARIZED);
  for (auto f = shape.finite_faces_begin(); f != shape.finite_faces_end(); ++f) {
    if (shape.classify(f) != AlphaShape::INTERIOR) continue;
    const Eigen::Vector3d& a = pts[f->vertex(0)->info()];
    const Eigen::Vector3d& b = pts[f->vertex(1)->info()];
    const Eigen::Vector3d& c = pts[f->vertex(2)->info()];
    roof.area_m2 += 0.5 * std::abs((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
    roof.roof_triangles.push_back(Triangle{a, b, c, SurfaceType::kRoof});
  }
  if (roof.area_m2 <= 0.0) return roof;
  roof.spacing_m = 1.0 / std::sqrt(static_cast<double>(roof.points) / roof.area_m2);
  const double offset = config.boundary_offset_spacing * roof.spacing_m;
  for (auto e = shape.alpha_shape_edges_begin(); e != shape.alpha_shape_edges_end(); ++e) {
    if (shape.classify(*e) != AlphaShape::REGULAR) continue;
    const auto f = e->first;
    const int i = e->second;
    const Eigen::Vector3d& p = pts[f->vertex(AlphaShape::ccw(i))->info()];
    const Eigen::Vector3d& q = pts[f->vertex(AlphaShape::cw(i))->info()];
    // The vertex opposite the edge in its interior face tells inside from outside.
    Eigen::Vector3d inner;
    if (!shape.is_infinite(f) && shape.classify(f) == AlphaShape::INTERIOR) {
      inner = pts[f->vertex(i)->info()];
    } else {
      const auto g = f->neighbor(i);
      inner = pts[g->vertex(g->index(f))->info()];
    }
    Eigen::Vector2d n(-(q.y() - p.y()), q.x() - p.x());
    if (n.norm() == 0.0) continue;
    n.normalize();
    if (n.dot(inner.head<2>() - p.head<2>()) > 0.0) n = -n;  // point outwards
    Eigen::Vector3d po = p, qo = q;
    po.head<2>() += offset * n;
    qo.head<2>() += offset * n;
    roof.outline.emplace_back(po, qo);
  }
  return roof;
}

}  // namespace

std::vector<Eigen::Vector3d> select_roof_points(const std::vector<Eigen::Vector3d>& xyz_world,
                                                const std::vector<std::uint8_t>& classification,
                                                const Eigen::Vector3d& origin, const AlsConfig& config,
                                                AlsStats* stats) {
  AlsStats local;
  AlsStats& st = stats ? *stats : local;
  bool is_roof[256] = {};
  for (int c : config.roof_classes)
    if (c >= 0 && c < 256) is_roof[c] = true;
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = std::min(xyz_world.size(), classification.size());
  st.points_read += xyz_world.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_roof[classification[i]]) continue;
    if (!xyz_world[i].allFinite()) {
      ++st.non_finite;
      continue;
    }
    ++st.roof_points;
    out.push_back(xyz_world[i] - origin);
  }
  return out;
}

std::vector<AlsRoof> build_als_roofs(const std::vector<Eigen::Vector3d>& roof_points_map, const AlsConfig& config,
                                     AlsStats* stats) {
  AlsStats local;
  AlsStats& st = stats ? *stats : local;
  std::vector<AlsRoof> roofs;
  if (roof_points_map.empty()) return roofs;
  for (const auto& idx : cluster_points(roof_points_map, config.cluster_cell_m)) {
    if (static_cast<int>(idx.size()) < config.min_cluster_points) {
      ++st.small_clusters;
      continue;
    }
    AlsRoof roof = alpha_shape_roof(roof_points_map, idx, config);
    if (roof.outline.empty()) {
      ++st.small_clusters;  // collinear / too sparse for the α-shape
      continue;
    }
    st.outline_edges += roof.outline.size();
    roofs.push_back(std::move(roof));
  }
  st.roofs += roofs.size();
  return roofs;
}

void sample_als_walls(const std::vector<AlsRoof>& roofs, const std::vector<Eigen::Vector3d>& roof_points_map,
                      const Dem* dem, const Eigen::Vector3d& origin, const AlsConfig& config, double spacing,
                      const SampleSink& sink, std::vector<Triangle>* wall_triangles, AlsStats* stats) {
  AlsStats local;
  AlsStats& st = stats ? *stats : local;
  const double step = config.spacing_m > 0.0 ? config.spacing_m : spacing;
  const auto ground = [&](double x, double y) {
    return dem ? dem->height_at(x + origin.x(), y + origin.y()) - origin.z() : std::numeric_limits<double>::quiet_NaN();
  };
  for (const AlsRoof& roof : roofs) {
    for (const auto& [p, q] : roof.outline) {
      const double len = (q.head<2>() - p.head<2>()).norm();
      const int m = std::max(1, static_cast<int>(std::ceil(len / step)));
      for (int k = 0; k < m; ++k) {  // the end point is the next edge's start
        const double t = static_cast<double>(k) / m;
        const Eigen::Vector3d e = p + t * (q - p);  // [P] III-A: roof edge height
        ++st.wall_lines;
        const double g = ground(e.x(), e.y());
        if (std::isnan(g)) {
          ++st.lines_without_dem;
          continue;
        }
        if (e.z() - g < config.min_wall_height_m) {
          ++st.low_walls;
          continue;
        }
        // [P] III-A: a vertical line of samples from the roof down to the floor height.
        for (int j = 0; e.z() - j * step > g; ++j) {
          sink(Eigen::Vector3d(e.x(), e.y(), e.z() - j * step), SampleSource::kAlsWall);
          ++st.wall_samples;
        }
        sink(Eigen::Vector3d(e.x(), e.y(), g), SampleSource::kAlsWall);
        ++st.wall_samples;
      }
      if (wall_triangles) {
        const double gp = ground(p.x(), p.y()), gq = ground(q.x(), q.y());
        if (!std::isnan(gp) && !std::isnan(gq)) {
          const Eigen::Vector3d pb(p.x(), p.y(), gp), qb(q.x(), q.y(), gq);
          wall_triangles->push_back(Triangle{p, q, qb, SurfaceType::kWall});
          wall_triangles->push_back(Triangle{p, qb, pb, SurfaceType::kWall});
        }
      }
    }
  }
  if (config.keep_roof_points) {  // [P] III-A: the roof points themselves
    for (const AlsRoof& roof : roofs)
      for (const std::uint32_t i : roof.point_indices) {
        sink(roof_points_map[i], SampleSource::kAlsRoof);
        ++st.roof_samples;
      }
  }
}

}  // namespace georeg::model
