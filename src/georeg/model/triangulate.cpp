#include "georeg/model/triangulate.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <cmath>
#include <deque>
#include <exception>
#include <list>

#include "georeg/model/polygon_area.h"

namespace georeg::model {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;  // index into the 3D vertices
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K, CGAL::Constrained_triangulation_face_base_2<K>>;  // nesting level
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Crossing constraints (self-intersecting rings) make CGAL throw instead of
// inventing intersection vertices: such rings are invalid GML and are skipped.
using Itag = CGAL::No_constraint_intersection_requiring_constructions_tag;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, Itag>;
using Face = CDT::Face_handle;

// Flood fill from the infinite face; crossing a constrained edge increments
// the nesting level. Faces at odd levels are inside the polygon (holes are at
// even levels), as in CGAL's polygon-with-holes example.
void mark_domains(CDT& cdt, Face start, int level, std::list<CDT::Edge>& border) {
  if (start->info() != -1) return;
  std::deque<Face> queue{start};
  while (!queue.empty()) {
    Face f = queue.front();
    queue.pop_front();
    if (f->info() != -1) continue;
    f->info() = level;
    for (int i = 0; i < 3; ++i) {
      Face n = f->neighbor(i);
      if (n->info() != -1) continue;
      if (cdt.is_constrained(CDT::Edge(f, i)))
        border.emplace_back(f, i);
      else
        queue.push_back(n);
    }
  }
}

void mark_domains(CDT& cdt) {
  for (Face f : cdt.all_face_handles()) f->info() = -1;
  std::list<CDT::Edge> border;
  mark_domains(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    CDT::Edge e = border.front();
    border.pop_front();
    Face n = e.first->neighbor(e.second);
    if (n->info() == -1) mark_domains(cdt, n, e.first->info() + 1, border);
  }
}

// Drops consecutive vertices closer than d (and the closing copy of the first).
std::vector<Eigen::Vector3d> clean_ring(const std::vector<Eigen::Vector3d>& ring, double d) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(ring.size());
  const double d2 = d * d;
  for (const auto& v : ring)
    if (out.empty() || (v - out.back()).squaredNorm() > d2) out.push_back(v);
  while (out.size() > 1 && (out.back() - out.front()).squaredNorm() <= d2) out.pop_back();
  return out;
}

bool finite(const std::vector<Eigen::Vector3d>& ring) {
  for (const auto& v : ring)
    if (!v.allFinite()) return false;
  return true;
}

double triangle_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

}  // namespace

std::vector<Triangle> triangulate(const Polygon& polygon, TriangulationStats* stats,
                                  const TriangulationConfig& config) {
  TriangulationStats local;
  TriangulationStats& st = stats ? *stats : local;
  ++st.polygons;
  std::vector<Triangle> out;

  // Rings without repeated vertices; holes with < 3 vertices are ignored.
  Polygon clean;
  clean.type = polygon.type;
  for (std::size_t r = 0; r < polygon.rings.size(); ++r) {
    if (!finite(polygon.rings[r])) {
      ++st.degenerate;
      return out;
    }
    auto ring = clean_ring(polygon.rings[r], config.merge_distance_m);
    if (ring.size() >= 3)
      clean.rings.push_back(std::move(ring));
    else if (r == 0)
      break;
  }
  Eigen::Vector3d n, c;
  if (clean.rings.empty() || clean.rings[0].size() < 3 || !polygon_plane(clean, &n, &c)) {
    ++st.degenerate;
    return out;
  }
  if (polygon_planarity_error(clean) > config.planarity_tolerance_m) ++st.non_planar;

  // Orthonormal basis (u, v) of the plane with u x v = n, so that CGAL's
  // counter-clockwise faces come out oriented like the exterior ring.
  const int axis = std::abs(n.x()) < std::abs(n.y()) ? (std::abs(n.x()) < std::abs(n.z()) ? 0 : 2)
                                                     : (std::abs(n.y()) < std::abs(n.z()) ? 1 : 2);
  const Eigen::Vector3d u = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
  const Eigen::Vector3d v = n.cross(u);

  std::vector<Eigen::Vector3d> vertices;
  CDT cdt;
  try {
    for (const auto& ring : clean.rings) {
      std::vector<CDT::Vertex_handle> handles;
      handles.reserve(ring.size());
      for (const auto& p : ring) {
        const Eigen::Vector3d q = p - c;
        const std::size_t before = cdt.number_of_vertices();
        CDT::Vertex_handle h = cdt.insert(K::Point_2(q.dot(u), q.dot(v)));
        if (cdt.number_of_vertices() > before) {  // a new vertex, not a repeated point
          h->info() = static_cast<int>(vertices.size());
          vertices.push_back(p);
        }
        handles.push_back(h);
      }
      for (std::size_t i = 0; i < handles.size(); ++i) {
        const auto& a = handles[i];
        const auto& b = handles[(i + 1) % handles.size()];
        if (a != b) cdt.insert_constraint(a, b);
      }
    }
  } catch (const std::exception&) {  // CGAL::Intersection_of_constraints_exception, precondition failures
    ++st.rejected;
    return out;
  }
  if (cdt.dimension() < 2) {
    ++st.degenerate;
    return out;
  }
  mark_domains(cdt);
  for (Face f : cdt.finite_face_handles()) {
    if (f->info() % 2 != 1) continue;
    const Eigen::Vector3d& a = vertices[f->vertex(0)->info()];
    const Eigen::Vector3d& b = vertices[f->vertex(1)->info()];
    const Eigen::Vector3d& d = vertices[f->vertex(2)->info()];
    if (!(triangle_area(a, b, d) >= config.min_triangle_area_m2)) {
      ++st.zero_area_triangles_dropped;
      continue;
    }
    out.push_back(Triangle{a, b, d, polygon.type});
  }
  if (out.empty()) ++st.degenerate;
  st.triangles += out.size();
  return out;
}

std::vector<Triangle> triangulate(const std::vector<Polygon>& polygons, TriangulationStats* stats,
                                  const TriangulationConfig& config) {
  std::vector<std::vector<Triangle>> parts(polygons.size());
  std::vector<TriangulationStats> part_stats(polygons.size());
  tbb::parallel_for(std::size_t{0}, polygons.size(),
                    [&](std::size_t i) { parts[i] = triangulate(polygons[i], &part_stats[i], config); });
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  std::vector<Triangle> out;
  out.reserve(total);
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  if (stats) {
    for (const auto& s : part_stats) {
      stats->polygons += s.polygons;
      stats->triangles += s.triangles;
      stats->degenerate += s.degenerate;
      stats->rejected += s.rejected;
      stats->non_planar += s.non_planar;
      stats->zero_area_triangles_dropped += s.zero_area_triangles_dropped;
    }
  }
  return out;
}

}  // namespace georeg::model
