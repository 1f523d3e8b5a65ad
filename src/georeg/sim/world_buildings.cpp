// True buildings from LoD2 polygons (DESIGN.md §7 "LoD2 walls are
// approximate"): per-facade wall offsets (closed corners), window openings
// with reveals, storey floors and partition walls inside, roof overhangs,
// parapets, balconies and dormers. Works on any LoD2 model (synthetic or
// real tiles): it only needs each polygon's type and building id.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "georeg/model/polygon_area.h"
#include "georeg/model/triangulate.h"
#include "georeg/sim/sim_random.h"
#include "georeg/sim/world_detail.h"

namespace georeg::sim::detail {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using model::Polygon;
using model::SurfaceType;
constexpr auto kBuildingLabel = sensors::Label::kBuilding;
constexpr double kKeyRes = 100.0;       // vertex keys: 1 cm
constexpr double kVerticalNz = 0.2;     // |n_z| below: a wall
constexpr double kFlatNz = 0.996;       // n_z above (≈ 5°): a flat roof
constexpr double kWindowMargin = 0.3;   // distance of a window to the wall outline [m]
constexpr double kDormerMargin = 0.6;   // distance of a dormer to the roof outline [m]
constexpr double kSlabThickness = 0.18; // balcony slab [m]
constexpr double kRailingHeight = 1.0;  // balcony railing [m]

using Key2 = std::pair<long long, long long>;
Key2 key2(const Vec3& p) { return {std::llround(p.x() * kKeyRes), std::llround(p.y() * kKeyRes)}; }
using Key3 = std::tuple<long long, long long, long long>;
Key3 key3(const Vec3& p) {
  return {std::llround(p.x() * kKeyRes), std::llround(p.y() * kKeyRes), std::llround(p.z() * kKeyRes)};
}

Eigen::Vector3f f(const Vec3& v) { return v.cast<float>(); }

void add_triangulated(const Polygon& p, Mesh* mesh, sensors::Label l, std::size_t* failed = nullptr) {
  const auto tris = model::triangulate(p);
  if (tris.empty() && failed) ++*failed;
  for (const auto& t : tris) mesh->add_triangle(f(t.a), f(t.b), f(t.c), l);
}

/// Even-odd point in polygon of 2D rings.
bool inside2(const std::vector<std::vector<Vec2>>& rings, const Vec2& p) { return point_in_rings(rings, p); }

/// 2D frame of a planar polygon: p = o + s·h + t·v.
struct PlaneFrame {
  Vec3 o, h, v, n;
  Vec2 to2(const Vec3& p) const { return {(p - o).dot(h), (p - o).dot(v)}; }
  Vec3 to3(double s, double t) const { return o + s * h + t * v; }
};

PlaneFrame wall_frame(const Polygon& p, const Vec3& n) {
  PlaneFrame F;
  F.n = n;
  F.o = p.rings[0][0];
  F.h = Vec3::UnitZ().cross(n).normalized();
  F.v = n.cross(F.h).normalized();  // in-plane, pointing up
  if (F.v.z() < 0) F.v = -F.v;
  return F;
}

std::vector<std::vector<Vec2>> rings2(const Polygon& p, const PlaneFrame& F) {
  std::vector<std::vector<Vec2>> out;
  for (const auto& r : p.rings) {
    std::vector<Vec2> q;
    for (const auto& v : r) q.push_back(F.to2(v));
    out.push_back(std::move(q));
  }
  return out;
}

/// Rectangle [s0,s1]x[t0,t1] lies inside the rings with a margin, and no ring vertex is inside it.
bool rect_fits(const std::vector<std::vector<Vec2>>& r2, double s0, double s1, double t0, double t1, double m) {
  const Vec2 c[4] = {{s0 - m, t0 - m}, {s1 + m, t0 - m}, {s1 + m, t1 + m}, {s0 - m, t1 + m}};
  for (const Vec2& p : c)
    if (!inside2(r2, p)) return false;
  for (const auto& ring : r2)
    for (const Vec2& p : ring)
      if (p.x() > s0 - m && p.x() < s1 + m && p.y() > t0 - m && p.y() < t1 + m) return false;
  return true;
}

struct BuildingContext {
  const ModelBuilding& b;
  const WorldConfig& cfg;
  double storey;
  SplitMix rng;
  Mesh* mesh;
  WorldStats* stats;
  double ground_z = 0.0, low_roof_z = 0.0;
  int storeys = 1;
  bool any_window = false;
};

/// Window holes of one wall polygon: appends the holes and the reveal faces.
void add_windows(BuildingContext& B, Polygon& wall, const Vec3& n) {
  const WorldConfig& c = B.cfg;
  const PlaneFrame F = wall_frame(wall, n);
  const auto r2 = rings2(wall, F);
  double smin = 1e300, smax = -1e300;
  for (const Vec2& p : r2[0]) {
    smin = std::min(smin, p.x());
    smax = std::max(smax, p.x());
  }
  const double width = smax - smin;
  const int cols = static_cast<int>(std::floor((width - 2.0 * kWindowMargin) / c.window_spacing_m));
  if (cols < 1) return;
  for (int k = 0; k < B.storeys; ++k) {
    const double z_floor = B.ground_z + k * B.storey;
    const double t0 = (z_floor + c.window_sill_m - F.o.z()) / F.v.z();
    const double t1 = t0 + c.window_height_m / F.v.z();
    for (int i = 0; i < cols; ++i) {
      const double sc = 0.5 * (smin + smax) + (i - 0.5 * (cols - 1)) * c.window_spacing_m;
      const double s0 = sc - 0.5 * c.window_width_m, s1 = sc + 0.5 * c.window_width_m;
      if (!rect_fits(r2, s0, s1, t0, t1, kWindowMargin)) continue;
      // A hole in the wall (clockwise seen from outside, opposite to the exterior ring).
      const Vec3 a = F.to3(s0, t0), b = F.to3(s1, t0), cc = F.to3(s1, t1), d = F.to3(s0, t1);
      wall.rings.push_back({a, d, cc, b});
      // Reveals: the opening's four faces through the wall thickness.
      const Vec3 in = -c.wall_thickness_m * n;
      B.mesh->add_quad(f(a), f(b), f(b + in), f(a + in), kBuildingLabel);
      B.mesh->add_quad(f(b), f(cc), f(cc + in), f(b + in), kBuildingLabel);
      B.mesh->add_quad(f(cc), f(d), f(d + in), f(cc + in), kBuildingLabel);
      B.mesh->add_quad(f(d), f(a), f(a + in), f(d + in), kBuildingLabel);
      ++B.stats->windows;
      B.any_window = true;
    }
  }
}

/// Balconies on one wall polygon, stacked on storeys 1.. at every other window column.
void add_balconies(BuildingContext& B, const Polygon& wall, const Vec3& n) {
  const WorldConfig& c = B.cfg;
  const PlaneFrame F = wall_frame(wall, n);
  const auto r2 = rings2(wall, F);
  double smin = 1e300, smax = -1e300;
  for (const Vec2& p : r2[0]) {
    smin = std::min(smin, p.x());
    smax = std::max(smax, p.x());
  }
  const int slots = static_cast<int>(std::floor((smax - smin) / (2.0 * c.window_spacing_m)));
  if (slots < 1) return;
  const Vec3 nh = Vec3(n.x(), n.y(), 0.0).normalized();
  for (int i = 0; i < slots; ++i) {
    const double sc = 0.5 * (smin + smax) + (i - 0.5 * (slots - 1)) * 2.0 * c.window_spacing_m;
    for (int k = 1; k < B.storeys; ++k) {
      const double z = B.ground_z + k * B.storey;
      const double t0 = (z - F.o.z()) / F.v.z();
      const double s0 = sc - 0.5 * c.balcony_width_m, s1 = sc + 0.5 * c.balcony_width_m;
      if (!rect_fits(r2, s0, s1, t0 - kSlabThickness, t0 + kRailingHeight, 0.1)) continue;
      const Vec3 a = F.to3(s0, t0), b = F.to3(s1, t0);
      const Vec3 out = c.balcony_depth_m * nh, up(0, 0, kRailingHeight), down(0, 0, -kSlabThickness);
      // Slab (top, bottom, front edge) and railing (front and sides).
      B.mesh->add_quad(f(a), f(b), f(b + out), f(a + out), kBuildingLabel);
      B.mesh->add_quad(f(a + down), f(b + down), f(b + out + down), f(a + out + down), kBuildingLabel);
      B.mesh->add_quad(f(a + out + down), f(b + out + down), f(b + out), f(a + out), kBuildingLabel);
      B.mesh->add_quad(f(a + out), f(b + out), f(b + out + up), f(a + out + up), kBuildingLabel);
      B.mesh->add_quad(f(a), f(a + out), f(a + out + up), f(a + up), kBuildingLabel);
      B.mesh->add_quad(f(b), f(b + out), f(b + out + up), f(b + up), kBuildingLabel);
      ++B.stats->balconies;
    }
  }
}

/// Dormers on a pitched roof polygon: a box with a vertical front and a flat top
/// running back into the roof.
void add_dormers(BuildingContext& B, const Polygon& roof, const Vec3& n, double area) {
  const double pitch = std::acos(std::clamp(n.z(), -1.0, 1.0));
  if (pitch < 20.0 * std::numbers::pi / 180.0 || pitch > 60.0 * std::numbers::pi / 180.0) return;
  PlaneFrame F;
  F.n = n;
  F.o = roof.rings[0][0];
  F.h = Vec3::UnitZ().cross(n).normalized();  // along the eaves
  F.v = n.cross(F.h).normalized();            // up the slope
  if (F.v.z() < 0) F.v = -F.v;
  const auto r2 = rings2(roof, F);
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Vec2& p : r2[0]) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 fwd = Vec3(n.x(), n.y(), 0.0).normalized();  // horizontal, down the slope
  const int count = area > 60.0 ? 2 : 1;
  for (int k = 0; k < count; ++k) {
    const double w = B.rng.uniform(1.5, 2.8), hd = B.rng.uniform(1.2, 1.8);
    const double back = hd / std::tan(pitch);           // flat top meets the roof this far behind the front
    const double slope_len = back / std::cos(pitch);    // the same distance measured in the roof plane
    const double s = B.rng.uniform(lo.x() + 0.5 * w + kDormerMargin, hi.x() - 0.5 * w - kDormerMargin);
    const double t = B.rng.uniform(lo.y() + kDormerMargin, hi.y() - slope_len - kDormerMargin);
    if (!(hi.x() - lo.x() > w + 2 * kDormerMargin) || !(hi.y() - lo.y() > slope_len + 2 * kDormerMargin)) return;
    if (!rect_fits(r2, s - 0.5 * w, s + 0.5 * w, t, t + slope_len, kDormerMargin)) continue;
    const Vec3 a0 = F.to3(s - 0.5 * w, t), a1 = F.to3(s + 0.5 * w, t);  // front foot on the roof
    const Vec3 up(0, 0, hd);
    const Vec3 b0 = a0 + up - back * fwd, b1 = a1 + up - back * fwd;     // back of the top, on the roof
    B.mesh->add_quad(f(a0), f(a1), f(a1 + up), f(a0 + up), kBuildingLabel);  // front
    B.mesh->add_quad(f(a0 + up), f(a1 + up), f(b1), f(b0), kBuildingLabel);  // top
    B.mesh->add_triangle(f(a0), f(a0 + up), f(b0), kBuildingLabel);          // cheeks
    B.mesh->add_triangle(f(a1), f(a1 + up), f(b1), kBuildingLabel);
    ++B.stats->dormers;
  }
}

/// Partition walls: lines across the footprint along its main axes, clipped to it.
void add_partitions(BuildingContext& B, const std::vector<std::vector<Vec2>>& fp, double z_top) {
  if (fp.empty() || fp[0].size() < 3) return;
  // Main axis: the longest edge of the outer ring.
  Vec2 axis(1, 0);
  double best = 0;
  for (std::size_t i = 0; i < fp[0].size(); ++i) {
    const Vec2 e = fp[0][(i + 1) % fp[0].size()] - fp[0][i];
    if (e.norm() > best) {
      best = e.norm();
      axis = e / e.norm();
    }
  }
  const double sp = B.cfg.partition_spacing_m;
  for (const Vec2& dir : {axis, Vec2(-axis.y(), axis.x())}) {
    const Vec2 nrm(-dir.y(), dir.x());
    double lo = 1e300, hi = -1e300;
    for (const auto& r : fp)
      for (const Vec2& p : r) {
        lo = std::min(lo, p.dot(nrm));
        hi = std::max(hi, p.dot(nrm));
      }
    for (double off = lo + sp * B.rng.uniform(0.6, 1.0); off < hi - 0.5 * sp; off += sp * B.rng.uniform(0.8, 1.2)) {
      // Intersections of the line {x: x·nrm = off} with every ring edge.
      std::vector<double> ts;
      for (const auto& r : fp)
        for (std::size_t i = 0; i < r.size(); ++i) {
          const Vec2& p = r[i];
          const Vec2& q = r[(i + 1) % r.size()];
          const double dp = p.dot(nrm) - off, dq = q.dot(nrm) - off;
          if ((dp < 0) == (dq < 0)) continue;
          const Vec2 x = p + (dp / (dp - dq)) * (q - p);
          ts.push_back(x.dot(dir));
        }
      std::sort(ts.begin(), ts.end());
      for (std::size_t i = 0; i + 1 < ts.size(); i += 2) {
        const double t0 = ts[i] + B.cfg.wall_thickness_m, t1 = ts[i + 1] - B.cfg.wall_thickness_m;
        if (t1 - t0 < 1.0) continue;
        const Vec2 p0 = off * nrm + t0 * dir, p1 = off * nrm + t1 * dir;
        B.mesh->add_quad(f(Vec3(p0.x(), p0.y(), B.ground_z)), f(Vec3(p1.x(), p1.y(), B.ground_z)),
                         f(Vec3(p1.x(), p1.y(), z_top)), f(Vec3(p0.x(), p0.y(), z_top)), kBuildingLabel);
        ++B.stats->partitions;
      }
    }
  }
}

void build_one(BuildingContext& B) {
  const WorldConfig& c = B.cfg;
  std::vector<Polygon> polys = B.b.polygons;
  std::vector<Vec3> normal(polys.size(), Vec3::Zero());
  std::vector<bool> ok(polys.size(), false);
  B.ground_z = 1e300;
  B.low_roof_z = 1e300;
  double top_z = -1e300;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    Vec3 n, cen;
    ok[i] = !polys[i].rings.empty() && polys[i].rings[0].size() >= 3 && model::polygon_plane(polys[i], &n, &cen);
    if (!ok[i]) continue;
    normal[i] = n;
    for (const auto& v : polys[i].rings[0]) {
      B.ground_z = std::min(B.ground_z, v.z());
      top_z = std::max(top_z, v.z());
    }
    if (polys[i].type == SurfaceType::kRoof || (std::abs(n.z()) >= kVerticalNz && n.z() > 0))
      for (const auto& v : polys[i].rings[0]) B.low_roof_z = std::min(B.low_roof_z, v.z());
  }
  if (B.ground_z > 1e299) return;
  if (B.low_roof_z > 1e299) B.low_roof_z = top_z;
  B.storeys = std::max(1, static_cast<int>(std::floor((B.low_roof_z - B.ground_z) / B.storey + 0.25)));

  // ---- facades and their offsets ([DESIGN §7] walls ±0.1–0.3 m) ----
  struct Facade {
    Vec2 n;
    double d, delta;
    std::size_t largest;
    double largest_area;
  };
  std::vector<Facade> facades;
  std::vector<int> facade_of(polys.size(), -1);
  for (std::size_t i = 0; i < polys.size(); ++i) {
    if (!ok[i] || std::abs(normal[i].z()) >= kVerticalNz) continue;
    const Vec2 n2 = normal[i].head<2>().normalized();
    const double d = n2.dot(polys[i].rings[0][0].head<2>());
    const double area = model::polygon_area(polys[i]);
    int found = -1;
    for (std::size_t k = 0; k < facades.size(); ++k)
      if (facades[k].n.dot(n2) > std::cos(20.0 * std::numbers::pi / 180.0) && std::abs(facades[k].d - d) < 0.5) {
        found = static_cast<int>(k);
        break;
      }
    if (found < 0) {
      const double delta = B.rng.sign() * B.rng.uniform(c.wall_offset_min_m, c.wall_offset_max_m);
      facades.push_back({n2, d, delta, i, area});
      found = static_cast<int>(facades.size() - 1);
    } else if (area > facades[static_cast<std::size_t>(found)].largest_area) {
      facades[static_cast<std::size_t>(found)].largest = i;
      facades[static_cast<std::size_t>(found)].largest_area = area;
    }
    facade_of[i] = found;
  }
  for (const Facade& fa : facades) B.stats->facade_offsets_m.push_back(fa.delta);
  B.stats->facades += facades.size();

  // Per-vertex displacement d with n_f·d = δ_f for every facade f at the vertex
  // (least squares): corners stay closed.
  std::map<Key2, std::pair<Eigen::Matrix2d, Vec2>> acc;
  std::set<std::pair<Key2, int>> seen;  // one equation per facade and vertex key
  for (std::size_t i = 0; i < polys.size(); ++i) {
    if (facade_of[i] < 0) continue;
    const Facade& fa = facades[static_cast<std::size_t>(facade_of[i])];
    for (const auto& ring : polys[i].rings)
      for (const auto& v : ring) {
        const Key2 k = key2(v);
        if (!seen.insert({k, facade_of[i]}).second) continue;
        auto& [A, bb] = acc.try_emplace(k, Eigen::Matrix2d::Zero(), Vec2::Zero()).first->second;
        A += fa.n * fa.n.transpose();
        bb += fa.n * fa.delta;
      }
  }
  const double max_shift = 3.0 * std::max(c.wall_offset_max_m, 1e-9);
  std::map<Key2, Vec2> shift;
  for (const auto& [k, Ab] : acc) {
    const auto& [A, bb] = Ab;
    Vec2 d = (A + 1e-6 * Eigen::Matrix2d::Identity()).ldlt().solve(bb);
    if (!(d.norm() <= max_shift)) d = bb / std::max(1.0, A.trace());
    shift[k] = d;
  }
  for (auto& p : polys)
    for (auto& ring : p.rings)
      for (auto& v : ring) {
        auto it = shift.find(key2(v));
        if (it != shift.end()) v.head<2>() += it->second;
      }

  // ---- walls: windows, balconies ----
  std::vector<bool> facade_windows(facades.size()), facade_balconies(facades.size());
  for (std::size_t k = 0; k < facades.size(); ++k) {
    facade_windows[k] = B.rng.bernoulli(c.window_probability);
    facade_balconies[k] = B.rng.bernoulli(c.balcony_probability);
  }
  std::size_t failed = 0;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    if (!ok[i] || facade_of[i] < 0) continue;
    const std::size_t fk = static_cast<std::size_t>(facade_of[i]);
    const Vec3 n = normal[i];
    if (facade_balconies[fk] && facades[fk].largest == i && B.storeys >= 2) add_balconies(B, polys[i], n);
    Polygon wall = polys[i];
    if (facade_windows[fk]) add_windows(B, wall, n);
    const std::size_t before = B.mesh->size();
    add_triangulated(wall, B.mesh, kBuildingLabel, &failed);
    if (B.mesh->size() == before && wall.rings.size() > polys[i].rings.size())
      add_triangulated(polys[i], B.mesh, kBuildingLabel);  // holes rejected: keep the plain wall
  }

  // ---- roofs: overhangs, parapets, dormers ----
  std::map<std::pair<Key3, Key3>, int> edge_count;
  auto edge_key = [](const Vec3& a, const Vec3& b) {
    Key3 ka = key3(a), kb = key3(b);
    if (kb < ka) std::swap(ka, kb);
    return std::make_pair(ka, kb);
  };
  std::vector<std::size_t> roofs;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    if (!ok[i] || facade_of[i] >= 0) continue;
    if (normal[i].z() <= 0.0 || polys[i].type == SurfaceType::kGround) continue;
    roofs.push_back(i);
    for (const auto& r : polys[i].rings)
      for (std::size_t k = 0; k < r.size(); ++k) ++edge_count[edge_key(r[k], r[(k + 1) % r.size()])];
  }
  const double overhang = B.rng.uniform(c.overhang_min_m, c.overhang_max_m);
  const bool parapet = B.rng.bernoulli(c.parapet_probability) && c.parapet_height_m > 0.0;
  bool counted_parapet = false;
  for (std::size_t i : roofs) {
    const Polygon& roof = polys[i];
    const Vec3 n = normal[i];
    const bool flat = n.z() > kFlatNz;
    add_triangulated(roof, B.mesh, kBuildingLabel, &failed);
    for (std::size_t ri = 0; ri < roof.rings.size(); ++ri) {
      const auto& r = roof.rings[ri];
      Vec3 cen = Vec3::Zero();
      for (const auto& v : r) cen += v;
      cen /= static_cast<double>(r.size());
      for (std::size_t k = 0; k < r.size(); ++k) {
        const Vec3& a = r[k];
        const Vec3& b = r[(k + 1) % r.size()];
        if ((b - a).norm() < 0.05 || edge_count[edge_key(a, b)] > 1) continue;  // shared with another roof face
        if (flat) {
          if (!parapet) continue;
          const Vec3 up(0, 0, c.parapet_height_m);
          B.mesh->add_quad(f(a), f(b), f(b + up), f(a + up), kBuildingLabel);
          counted_parapet = true;
        } else if (overhang > 0.0) {
          Vec3 o = (b - a).normalized().cross(n).normalized();
          // Away from the face (outer ring) or into the hole (inner rings).
          const double side = o.dot(0.5 * (a + b) - cen);
          if ((ri == 0 && side < 0) || (ri > 0 && side > 0)) o = -o;
          B.mesh->add_quad(f(a), f(b), f(b + overhang * o), f(a + overhang * o), kBuildingLabel);
          ++B.stats->overhang_edges;
        }
      }
    }
    const double area = model::polygon_area(roof);
    if (!flat && area >= 25.0 && B.rng.bernoulli(c.dormer_probability)) add_dormers(B, roof, n, area);
  }
  if (counted_parapet) ++B.stats->parapets;

  // ---- ground surface, storey floors, partitions ----
  std::vector<std::vector<Vec2>> footprint;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    if (!ok[i] || facade_of[i] >= 0 || (polys[i].type != SurfaceType::kGround && normal[i].z() > 0.0)) continue;
    add_triangulated(polys[i], B.mesh, kBuildingLabel, &failed);
    if (footprint.empty() && polys[i].type == SurfaceType::kGround)
      for (const auto& r : polys[i].rings) {
        std::vector<Vec2> q;
        for (const auto& v : r) q.push_back(v.head<2>());
        footprint.push_back(std::move(q));
      }
    if (c.interiors && B.any_window && polys[i].type == SurfaceType::kGround) {
      for (int k = 1; k < B.storeys; ++k) {
        Polygon floor = polys[i];
        for (auto& r : floor.rings)
          for (auto& v : r) v.z() = B.ground_z + k * B.storey;
        add_triangulated(floor, B.mesh, kBuildingLabel);
        ++B.stats->interior_floors;
      }
    }
  }
  if (c.interiors && B.any_window)
    add_partitions(B, footprint, std::min(B.low_roof_z, B.ground_z + B.storeys * B.storey) - 0.05);
}

}  // namespace

bool point_in_ring(const std::vector<Eigen::Vector2d>& r, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
    if ((r[i].y() > p.y()) != (r[j].y() > p.y()) &&
        p.x() < (r[j].x() - r[i].x()) * (p.y() - r[i].y()) / (r[j].y() - r[i].y()) + r[i].x())
      in = !in;
  }
  return in;
}

bool point_in_rings(const std::vector<std::vector<Eigen::Vector2d>>& rings, const Eigen::Vector2d& p) {
  bool in = false;
  for (const auto& r : rings) in = in != point_in_ring(r, p);
  return in;
}

void add_true_buildings(const std::vector<ModelBuilding>& buildings, double storey_height, const WorldConfig& cfg,
                        std::uint64_t seed, Mesh* mesh, WorldStats* stats) {
  for (std::size_t i = 0; i < buildings.size(); ++i) {
    BuildingContext B{buildings[i], cfg, storey_height, SplitMix(substream(seed, i)), mesh, stats};
    build_one(B);
  }
}

}  // namespace georeg::sim::detail
