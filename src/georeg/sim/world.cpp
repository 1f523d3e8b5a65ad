// build_world(): the true world from a City (DESIGN.md §7).
#include "georeg/sim/world.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "georeg/sim/sim_random.h"
#include "georeg/sim/world_detail.h"

namespace georeg::sim {
namespace {

using Vec2 = Eigen::Vector2d;
using detail::Occupancy;
constexpr double kOccupancyCell = 1.0;  // [m]
enum Stream : std::uint64_t { kRemoved = 1, kAdded = 2, kBuildings = 3, kGround = 4, kClutter = 5, kCorridors = 6 };

void check(const WorldConfig& c) {
  auto fail = [](const std::string& w) { throw std::invalid_argument("world config: " + w); };
  auto order = [&](double lo, double hi, const char* name) {
    if (!(lo >= 0.0) || !(hi >= lo)) fail(std::string(name) + ": expected 0 <= min <= max");
  };
  order(c.wall_offset_min_m, c.wall_offset_max_m, "wall_offset_min_m/wall_offset_max_m");
  order(c.overhang_min_m, c.overhang_max_m, "overhang_min_m/overhang_max_m");
  order(c.tree_height_min_m, c.tree_height_max_m, "tree_height_min_m/tree_height_max_m");
  if (!(c.ground_cell_m > 0.0)) fail("ground_cell_m must be positive");
  if (!(c.window_spacing_m > c.window_width_m)) fail("window_spacing_m must exceed window_width_m");
  if (!(c.partition_spacing_m > 0.0)) fail("partition_spacing_m must be positive");
  if (!(c.ground_roughness_scale_m > 0.0) || !(c.dem_error_scale_m > 0.0)) fail("noise scales must be positive");
  if (c.removed_buildings < 0 || c.added_buildings < 0) fail("removed/added_buildings must be >= 0");
}

std::vector<std::vector<Vec2>> ground_rings(const detail::ModelBuilding& b) {
  // The largest ground polygon, else the bottom outline of the walls' xy hull.
  const model::Polygon* best = nullptr;
  double best_area = -1.0;
  for (const auto& p : b.polygons) {
    if (p.type != model::SurfaceType::kGround || p.rings.empty()) continue;
    double a = 0.0;
    const auto& r = p.rings[0];
    for (std::size_t i = 0; i < r.size(); ++i) a += r[i].x() * r[(i + 1) % r.size()].y() - r[(i + 1) % r.size()].x() * r[i].y();
    if (std::abs(a) > best_area) {
      best_area = std::abs(a);
      best = &p;
    }
  }
  std::vector<std::vector<Vec2>> out;
  if (best) {
    for (const auto& r : best->rings) {
      std::vector<Vec2> q;
      for (const auto& v : r) q.push_back(v.head<2>());
      out.push_back(std::move(q));
    }
    return out;
  }
  // Convex hull of all vertices (Andrew's monotone chain).
  std::vector<Vec2> pts;
  for (const auto& p : b.polygons)
    for (const auto& r : p.rings)
      for (const auto& v : r) pts.push_back(v.head<2>());
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& c) { return a.x() < c.x() || (a.x() == c.x() && a.y() < c.y()); });
  if (pts.size() < 3) return out;
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& c) { return (a - o).x() * (c - o).y() - (a - o).y() * (c - o).x(); };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k > 0 ? k - 1 : 0);
  out.push_back(std::move(h));
  return out;
}

void fill_box(Occupancy& occ, const Vec2& center, const Vec2& dir, double half_len, double half_w, std::uint8_t v) {
  const Vec2 n(-dir.y(), dir.x());
  std::vector<Vec2> r = {center - half_len * dir - half_w * n, center + half_len * dir - half_w * n,
                         center + half_len * dir + half_w * n, center - half_len * dir + half_w * n};
  occ.fill_polygon({r}, v);
}

/// Free corridors between the buildings of a real tile (for movers and parked cars).
std::vector<detail::MapStreet> find_corridors(Occupancy& occ, const Eigen::AlignedBox2d& b, std::uint64_t seed) {
  SplitMix r(seed);
  std::vector<detail::MapStreet> out;
  constexpr double kHalfWidth = 3.0, kMinLen = 30.0, kStep = 1.0;
  const int attempts = std::max(10, static_cast<int>(b.volume() / 2500.0));
  for (int k = 0; k < attempts && out.size() < 40; ++k) {
    const Vec2 p(r.uniform(b.min().x(), b.max().x()), r.uniform(b.min().y(), b.max().y()));
    const double ang = r.uniform(0.0, std::numbers::pi);
    const Vec2 d(std::cos(ang), std::sin(ang));
    auto clear = [&](const Vec2& q) {
      return b.contains(q) && occ.at(q.x(), q.y()) == detail::kFree && occ.clear_of_buildings(q.x(), q.y(), kHalfWidth);
    };
    if (!clear(p)) continue;
    double lo = 0.0, hi = 0.0;
    while (clear(p + (hi + kStep) * d) && hi < 300.0) hi += kStep;
    while (clear(p - (lo + kStep) * d) && lo < 300.0) lo += kStep;
    if (lo + hi < kMinLen) continue;
    detail::MapStreet s{p - lo * d, p + hi * d, 2.0 * kHalfWidth, 0.0};
    fill_box(occ, 0.5 * (s.a + s.b), d, 0.5 * (lo + hi), kHalfWidth - 1.0, detail::kCorridor);
    out.push_back(s);
  }
  return out;
}

}  // namespace

namespace detail {

bool Occupancy::clear_of_buildings(double x, double y, double r) const {
  const int k = static_cast<int>(std::ceil(r / cell));
  for (int dy = -k; dy <= k; ++dy)
    for (int dx = -k; dx <= k; ++dx) {
      const double qx = x + dx * cell, qy = y + dy * cell;
      if (std::hypot(dx * cell, dy * cell) > r + 0.5 * cell) continue;
      if (inside(qx, qy) && at(qx, qy) == kBuilding) return false;
    }
  return at(x, y) != kBuilding;
}

void Occupancy::fill_polygon(const std::vector<std::vector<Eigen::Vector2d>>& rings, std::uint8_t v) {
  if (rings.empty() || rings[0].empty()) return;
  Eigen::AlignedBox2d bb;
  for (const auto& p : rings[0]) bb.extend(p);
  const int ix0 = std::max(0, static_cast<int>(std::floor((bb.min().x() - x0) / cell)));
  const int iy0 = std::max(0, static_cast<int>(std::floor((bb.min().y() - y0) / cell)));
  const int ix1 = std::min(nx - 1, static_cast<int>(std::floor((bb.max().x() - x0) / cell)));
  const int iy1 = std::min(ny - 1, static_cast<int>(std::floor((bb.max().y() - y0) / cell)));
  for (int iy = iy0; iy <= iy1; ++iy)
    for (int ix = ix0; ix <= ix1; ++ix)
      if (point_in_rings(rings, Eigen::Vector2d(x0 + (ix + 0.5) * cell, y0 + (iy + 0.5) * cell))) ref(ix, iy) = v;
}

}  // namespace detail

WorldConfig world_preset(const std::string& name) {
  WorldConfig c;
  if (name == "campus") return c;
  if (name == "canyon") {
    c.tree_density_per_ha = 8.0;
    c.park_tree_density_per_ha = 80.0;
    c.people_per_ha = 15.0;
    c.moving_cars_per_km = 15.0;
    c.balcony_probability = 0.5;
    return c;
  }
  if (name == "vegetation") {
    c.tree_density_per_ha = 150.0;
    c.park_tree_density_per_ha = 250.0;
    c.street_tree_spacing_m = 10.0;
    c.bush_density_per_ha = 200.0;
    c.people_per_ha = 1.0;
    c.moving_cars_per_km = 2.0;
    c.parked_car_probability = 0.2;
    c.fence_probability = 0.5;
    return c;
  }
  if (name == "model") {
    c.wall_offset_min_m = c.wall_offset_max_m = 0.0;
    c.overhang_min_m = c.overhang_max_m = 0.0;
    c.parapet_probability = c.balcony_probability = c.dormer_probability = c.window_probability = 0.0;
    c.interiors = false;
    c.ground_roughness_m = c.dem_error_m = c.kerb_height_m = 0.0;
    c.tree_density_per_ha = c.park_tree_density_per_ha = c.street_tree_spacing_m = c.bush_density_per_ha = 0.0;
    c.people_per_ha = c.parked_car_spacing_m = c.moving_cars_per_km = c.pole_spacing_m = c.fence_probability = 0.0;
    return c;
  }
  throw std::invalid_argument("unknown world preset '" + name + "' (expected campus, canyon, vegetation or model)");
}

World build_world(const City& city, const WorldConfig& cfg, std::uint64_t seed) {
  check(cfg);
  World w;
  w.crs = city.crs;
  w.origin = city.origin;
  if (city.bounds.isEmpty()) throw std::invalid_argument("build_world: the city has empty bounds");
  const Vec2 o2 = city.origin.head<2>();
  Eigen::AlignedBox2d bounds(city.bounds.min() - o2, city.bounds.max() - o2);
  bounds.min() -= Vec2::Constant(cfg.ground_margin_m);
  bounds.max() += Vec2::Constant(cfg.ground_margin_m);
  w.bounds = bounds;

  // Model buildings (map frame), in order of first appearance.
  std::vector<detail::ModelBuilding> buildings;
  {
    std::map<std::string, std::size_t> index;
    for (const auto& p : city.lod2) {
      auto [it, fresh] = index.try_emplace(p.building, buildings.size());
      if (fresh) buildings.push_back({p.building, {}});
      model::Polygon q = p;
      for (auto& r : q.rings)
        for (auto& v : r) v -= city.origin;
      buildings[it->second].polygons.push_back(std::move(q));
    }
  }

  // Occupancy raster for placing things.
  Occupancy occ;
  occ.cell = kOccupancyCell;
  occ.x0 = bounds.min().x();
  occ.y0 = bounds.min().y();
  occ.nx = static_cast<int>(std::ceil(bounds.sizes().x() / occ.cell)) + 1;
  occ.ny = static_cast<int>(std::ceil(bounds.sizes().y() / occ.cell)) + 1;
  occ.c.assign(static_cast<std::size_t>(occ.nx) * static_cast<std::size_t>(occ.ny), detail::kFree);
  std::vector<detail::MapStreet> streets;
  for (const Street& s : city.streets) {
    detail::MapStreet m{s.a - o2, s.b - o2, s.width_m, s.sidewalk_m};
    const Vec2 d = (m.b - m.a).normalized();
    fill_box(occ, 0.5 * (m.a + m.b), d, 0.5 * (m.b - m.a).norm() + 0.5 * m.width, 0.5 * m.width, detail::kSidewalk);
    streets.push_back(m);
  }
  for (const auto& m : streets) {
    const Vec2 d = (m.b - m.a).normalized();
    fill_box(occ, 0.5 * (m.a + m.b), d, 0.5 * (m.b - m.a).norm() + 0.5 * m.width, 0.5 * m.width - m.sidewalk,
             detail::kCarriageway);
  }
  for (const Block& b : city.blocks) {
    if (b.use != BlockUse::kPark && b.use != BlockUse::kSquare) continue;
    const Eigen::AlignedBox2d mb(b.box.min() - o2, b.box.max() - o2);
    fill_box(occ, mb.center(), Vec2::UnitX(), 0.5 * mb.sizes().x(), 0.5 * mb.sizes().y(),
             b.use == BlockUse::kPark ? detail::kPark : detail::kSquare);
  }
  for (const auto& b : buildings) occ.fill_polygon(ground_rings(b), detail::kBuilding);

  // Demolished: in the model, not in the world (their ground stays free of clutter).
  {
    SplitMix r(substream(seed, kRemoved));
    std::vector<std::size_t> idx(buildings.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(cfg.removed_buildings), idx.size());
    for (std::size_t i = 0; i < n; ++i) std::swap(idx[i], idx[i + static_cast<std::size_t>(r.index(static_cast<int>(idx.size() - i)))]);
    std::vector<bool> removed(buildings.size(), false);
    for (std::size_t i = 0; i < n; ++i) removed[idx[i]] = true;
    std::vector<detail::ModelBuilding> kept;
    for (std::size_t i = 0; i < buildings.size(); ++i) {
      if (removed[i]) {
        w.stats.removed_building_ids.push_back(buildings[i].id);
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        std::size_t n_v = 0;
        for (const auto& poly : buildings[i].polygons)
          for (const auto& ring : poly.rings)
            for (const auto& vtx : ring) {
              sum += vtx.head<2>();
              ++n_v;
            }
        w.stats.removed_building_centres.push_back(sum / double(std::max<std::size_t>(n_v, 1)) + o2);
      } else {
        kept.push_back(std::move(buildings[i]));
      }
    }
    buildings = std::move(kept);
  }

  // New buildings the model lacks, on free ground.
  {
    SplitMix r(substream(seed, kAdded));
    int added = 0;
    for (int attempt = 0; attempt < 500 * cfg.added_buildings && added < cfg.added_buildings; ++attempt) {
      const double L = r.uniform(8.0, 18.0), W = r.uniform(7.0, 12.0), ang = r.uniform(0.0, std::numbers::pi);
      const Vec2 c(r.uniform(bounds.min().x() + 20.0, bounds.max().x() - 20.0),
                   r.uniform(bounds.min().y() + 20.0, bounds.max().y() - 20.0));
      const Vec2 u(std::cos(ang), std::sin(ang)), v(-u.y(), u.x());
      bool free = true;
      for (double a = -0.5 * L - 3.0; a <= 0.5 * L + 3.0 && free; a += 1.0)
        for (double b = -0.5 * W - 3.0; b <= 0.5 * W + 3.0 && free; b += 1.0) {
          const Vec2 q = c + a * u + b * v;
          const std::uint8_t cell = occ.at(q.x(), q.y());
          free = cell == detail::kFree || cell == detail::kPark || cell == detail::kSquare;
        }
      if (!free) continue;
      BuildingInfo bi;
      bi.id = "SIM_ADDED" + std::to_string(added);
      const Vec2 cw = c + o2;
      bi.footprint = {{cw - 0.5 * L * u - 0.5 * W * v, cw + 0.5 * L * u - 0.5 * W * v, cw + 0.5 * L * u + 0.5 * W * v,
                       cw - 0.5 * L * u + 0.5 * W * v}};
      double gz = 1e300;
      for (const Vec2& p : bi.footprint[0]) {
        const double h = city.dem.empty() ? city.origin.z() : city.dem.height_at(p.x(), p.y());
        gz = std::min(gz, std::isfinite(h) ? h : city.origin.z());
      }
      bi.ground_z = gz;
      bi.storeys = 1 + r.index(4);
      bi.roof = r.bernoulli(0.5) ? RoofShape::kGabled : RoofShape::kFlat;
      bi.eave_z = gz + bi.storeys * city.storey_height_m;
      bi.top_z = bi.roof == RoofShape::kFlat ? bi.eave_z : bi.eave_z + 0.5 * W * std::tan(35.0 * std::numbers::pi / 180.0);
      auto polys = building_polygons(bi);
      detail::ModelBuilding mb{bi.id, {}};
      for (auto p : polys) {
        w.stats.added_building_lod2.push_back(p);
        for (auto& ring : p.rings)
          for (auto& vtx : ring) vtx -= city.origin;
        mb.polygons.push_back(std::move(p));
      }
      occ.fill_polygon(ground_rings(mb), detail::kBuilding);
      buildings.push_back(std::move(mb));
      w.stats.added_building_ids.push_back(bi.id);
      w.stats.added_building_centres.push_back(cw);
      ++added;
    }
    if (added < cfg.added_buildings)
      spdlog::warn("build_world: placed {} of {} added buildings (no more free ground)", added, cfg.added_buildings);
  }

  detail::add_true_buildings(buildings, city.storey_height_m, cfg, substream(seed, kBuildings), &w.mesh, &w.stats);
  if (streets.empty()) streets = find_corridors(occ, bounds, substream(seed, kCorridors));
  w.ground = detail::make_ground(city.dem, city.origin, bounds, occ, cfg, substream(seed, kGround));
  detail::add_clutter(city, streets, occ, cfg, substream(seed, kClutter), &w);

  for (std::size_t i = 0; i < w.mesh.triangles.size(); ++i) {
    const auto& t = w.mesh.triangles[i];
    const Eigen::Vector3d a = w.mesh.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d b = w.mesh.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d c = w.mesh.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    w.stats.area_m2[static_cast<std::size_t>(w.mesh.labels[i])] += 0.5 * (b - a).cross(c - a).norm();
  }
  w.stats.area_m2[static_cast<std::size_t>(sensors::Label::kGround)] +=
      (w.ground.nx - 1) * (w.ground.ny - 1) * w.ground.cell * w.ground.cell;
  return w;
}

}  // namespace georeg::sim
