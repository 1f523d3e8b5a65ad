// Clutter of the true world (DESIGN.md §7): trees and bushes (vegetation),
// people and cars, some of them moving (person / vehicle), street lamps,
// sign poles and fences (other).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "georeg/sim/sim_random.h"
#include "georeg/sim/world_detail.h"

namespace georeg::sim::detail {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using sensors::Label;
constexpr double kHa = 1.0e4;  // m² per hectare
enum Prototype : int { kPersonTall = 0, kPersonShort = 1, kCar = 2, kVan = 3 };
// Random streams per clutter kind (adding people does not move the trees).
enum Stream : std::uint64_t { kTrees = 11, kBushes = 12, kPeople = 13, kCars = 14, kPoles = 15, kFences = 16 };

struct Ctx {
  const City& city;
  const std::vector<MapStreet>& streets;
  const Occupancy& occ;
  const WorldConfig& cfg;
  World& w;
  Eigen::AlignedBox2d bounds;  // map frame, where clutter may go
  bool walkable(double x, double y) const {
    const std::uint8_t c = occ.at(x, y);
    if (c == kSidewalk || c == kSquare || c == kPark) return true;
    return !city.synthetic && (c == kFree || c == kCorridor);
  }
  double gz(double x, double y) const { return w.ground.height(x, y); }
  Vec3 on_ground(const Vec2& p) const { return Vec3(p.x(), p.y(), gz(p.x(), p.y())); }
};

Eigen::Matrix3d random_rotation(SplitMix& r) {
  return (Eigen::AngleAxisd(r.uniform(0, 2 * std::numbers::pi), Vec3::UnitZ()) *
          Eigen::AngleAxisd(r.uniform(-0.5, 0.5), Vec3::UnitX()))
      .toRotationMatrix();
}

void add_tree(Ctx& C, const Vec2& p, SplitMix& r) {
  const double H = r.uniform(C.cfg.tree_height_min_m, C.cfg.tree_height_max_m);
  const double trunk_h = r.uniform(0.3, 0.45) * H;
  const double trunk_r = 0.08 + 0.012 * H;
  const double crown_r = r.uniform(0.2, 0.32) * H;
  const double crown_half_h = 0.5 * (H - trunk_h);
  const Vec3 base = C.on_ground(p) - Vec3(0, 0, 0.2);  // the trunk starts slightly below the rough ground
  add_prism(C.w.mesh, base, trunk_r, trunk_h + crown_half_h + 0.2, 6, Label::kVegetation);
  const Vec3 centre = base + Vec3(0, 0, 0.2 + trunk_h + crown_half_h);
  // The crown is a cluster of leaf clumps with gaps, so some rays get through.
  const double clump_r = std::max(0.4, 0.4 * crown_r);
  const int clumps = std::clamp(static_cast<int>(std::round(2.5 * crown_r * crown_r * crown_half_h / (clump_r * clump_r * clump_r))), 6, 40);
  for (int k = 0; k < clumps; ++k) {
    Vec3 u;
    do u = Vec3(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
    while (u.squaredNorm() > 1.0);
    const Vec3 c = centre + Vec3(u.x() * crown_r, u.y() * crown_r, u.z() * crown_half_h) * 0.8;
    const double s = clump_r * r.uniform(0.7, 1.3);
    add_blob(C.w.mesh, c, Vec3(s, s, 0.8 * s), random_rotation(r), Label::kVegetation);
  }
  ++C.w.stats.trees;
}

void add_bush(Ctx& C, const Vec2& p, SplitMix& r) {
  const int n = 3 + r.index(4);
  const Vec3 g = C.on_ground(p);
  for (int k = 0; k < n; ++k) {
    const double s = r.uniform(0.35, 0.9);
    const Vec3 c = g + Vec3(r.uniform(-0.8, 0.8), r.uniform(-0.8, 0.8), 0.6 * s);
    add_blob(C.w.mesh, c, Vec3(s, s, 0.8 * s), random_rotation(r), Label::kVegetation);
  }
  ++C.w.stats.bushes;
}

/// Random points in `box` where ok(p), as many as `per_ha` per hectare of the
/// area where ok holds (counted on the occupancy cells), by rejection sampling.
template <class Ok, class F>
void scatter(const Ctx& C, const Eigen::AlignedBox2d& box, double per_ha, SplitMix& r, Ok&& ok, F&& f) {
  if (per_ha <= 0.0 || box.isEmpty()) return;
  const double cell = C.occ.cell;
  std::size_t cells = 0;
  for (double y = box.min().y() + 0.5 * cell; y < box.max().y(); y += cell)
    for (double x = box.min().x() + 0.5 * cell; x < box.max().x(); x += cell) cells += ok(Vec2(x, y));
  const double expected = static_cast<double>(cells) * cell * cell / kHa * per_ha;
  std::size_t n = static_cast<std::size_t>(std::floor(expected));
  if (r.uniform() < expected - static_cast<double>(n)) ++n;
  const std::size_t max_attempts = 100 * n + 100;
  for (std::size_t placed = 0, attempts = 0; placed < n && attempts < max_attempts; ++attempts) {
    const Vec2 p(r.uniform(box.min().x(), box.max().x()), r.uniform(box.min().y(), box.max().y()));
    if (!ok(p)) continue;
    f(p);
    ++placed;
  }
}

Eigen::AlignedBox2d to_map(const Eigen::AlignedBox2d& b, const Eigen::Vector3d& o) {
  return Eigen::AlignedBox2d(b.min() - o.head<2>(), b.max() - o.head<2>());
}

/// A ground path from p along dir, at most `len` long, only over cells where ok(x, y).
template <class Ok>
std::vector<Vec3> ground_path(const Ctx& C, const Vec2& p, const Vec2& dir, double len, double step, Ok&& ok) {
  std::vector<Vec3> path{C.on_ground(p)};
  for (double s = step; s <= len; s += step) {
    const Vec2 q = p + s * dir;
    if (!ok(q.x(), q.y())) break;
    path.push_back(C.on_ground(q));
  }
  return path;
}

void add_static(Ctx& C, int proto, const Vec3& at, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = at;
  append_transformed(C.w.mesh, C.w.prototypes[static_cast<std::size_t>(proto)], T);
}

/// The street whose sidewalk (or corridor) contains p, with p's side; nullptr if none.
const MapStreet* street_at(const Ctx& C, const Vec2& p) {
  for (const MapStreet& s : C.streets) {
    const Vec2 d = (s.b - s.a).normalized();
    const double along = (p - s.a).dot(d), across = std::abs(Vec2(-d.y(), d.x()).dot(p - s.a));
    if (along >= 0 && along <= (s.b - s.a).norm() && across <= 0.5 * s.width) return &s;
  }
  return nullptr;
}

void trees(Ctx& C, std::uint64_t seed) {
  SplitMix r(substream(seed, kTrees));
  const auto ok_site = [&](const Vec2& p, double clear) {
    const std::uint8_t c = C.occ.at(p.x(), p.y());
    return c != kCarriageway && c != kBuilding && c != kCorridor && C.occ.clear_of_buildings(p.x(), p.y(), clear);
  };
  for (const Block& b : C.city.blocks)
    if (b.use == BlockUse::kPark)
      scatter(C, to_map(b.box, C.w.origin), C.cfg.park_tree_density_per_ha, r,
              [&](const Vec2& p) { return C.occ.at(p.x(), p.y()) == kPark && ok_site(p, 2.0); },
              [&](const Vec2& p) { add_tree(C, p, r); });
  scatter(C, C.bounds, C.cfg.tree_density_per_ha, r,
          [&](const Vec2& p) {
            const std::uint8_t c = C.occ.at(p.x(), p.y());
            return (c == kFree || c == kSquare) && ok_site(p, 2.0);
          },
          [&](const Vec2& p) { add_tree(C, p, r); });
  if (C.cfg.street_tree_spacing_m > 0.0)
    for (const MapStreet& s : C.streets) {
      if (s.sidewalk <= 0.0) continue;
      const Vec2 d = (s.b - s.a).normalized(), nrm(-d.y(), d.x());
      const double L = (s.b - s.a).norm();
      for (int side : {-1, 1})
        for (double t = r.uniform(0.0, C.cfg.street_tree_spacing_m); t < L; t += C.cfg.street_tree_spacing_m) {
          const Vec2 p = s.a + t * d + side * (0.5 * s.width - 0.5 * s.sidewalk) * nrm;
          if (C.occ.at(p.x(), p.y()) == kSidewalk && C.occ.clear_of_buildings(p.x(), p.y(), 2.5) && r.bernoulli(0.8))
            add_tree(C, p, r);
        }
    }
  SplitMix rb(substream(seed, kBushes));
  scatter(C, C.bounds, C.cfg.bush_density_per_ha, rb,
          [&](const Vec2& p) {
            const std::uint8_t c = C.occ.at(p.x(), p.y());
            return (c == kFree || c == kPark) && C.occ.clear_of_buildings(p.x(), p.y(), 0.5);
          },
          [&](const Vec2& p) { add_bush(C, p, rb); });
}

void people(Ctx& C, std::uint64_t seed) {
  SplitMix r(substream(seed, kPeople));
  const auto site = [&](const Vec2& p) { return C.walkable(p.x(), p.y()) && C.occ.clear_of_buildings(p.x(), p.y(), 0.5); };
  scatter(C, C.bounds, C.cfg.people_per_ha, r, site, [&](const Vec2& p) {
    const int proto = r.bernoulli(0.5) ? kPersonTall : kPersonShort;
    const double yaw = r.uniform(0, 2 * std::numbers::pi);
    ++C.w.stats.people;
    if (!r.bernoulli(C.cfg.moving_people_share)) {
      add_static(C, proto, C.on_ground(p), yaw);
      return;
    }
    Vec2 dir(std::cos(yaw), std::sin(yaw));
    if (const MapStreet* s = street_at(C, p)) dir = (s->b - s->a).normalized() * (r.bernoulli(0.5) ? 1.0 : -1.0);
    auto path = ground_path(C, p, dir, r.uniform(15.0, 60.0), 1.0,
                            [&](double x, double y) { return C.walkable(x, y) && C.occ.clear_of_buildings(x, y, 0.3); });
    if (path.size() < 3) {
      add_static(C, proto, C.on_ground(p), yaw);
      return;
    }
    MovingObject m;
    m.prototype = proto;
    m.label = Label::kPerson;
    m.path = std::move(path);
    m.speed_mps = C.cfg.person_speed_mps * r.uniform(0.8, 1.2);
    m.phase_m = r.uniform(0.0, 100.0);
    C.w.movers.push_back(std::move(m));
    ++C.w.stats.moving_people;
  });
}

void cars(Ctx& C, std::uint64_t seed) {
  SplitMix r(substream(seed, kCars));
  for (const MapStreet& s : C.streets) {
    const Vec2 d = (s.b - s.a).normalized(), nrm(-d.y(), d.x());
    const double L = (s.b - s.a).norm();
    const double yaw = std::atan2(d.y(), d.x());
    const double kerb = 0.5 * s.width - s.sidewalk;  // carriageway half width
    // Parked cars along both kerbs, only where the kerb runs beside them (not in crossings).
    if (C.cfg.parked_car_spacing_m > 0.0 && s.sidewalk > 0.0)
      for (int side : {-1, 1})
        for (double t = 0.5 * C.cfg.parked_car_spacing_m; t < L; t += C.cfg.parked_car_spacing_m) {
          if (!r.bernoulli(C.cfg.parked_car_probability)) continue;
          const bool van = r.bernoulli(0.15);
          const double half_len = van ? 2.6 : 2.25, half_w = van ? 1.0 : 0.9;
          const Vec2 c = s.a + t * d + side * (kerb - half_w - 0.25) * nrm;
          bool fits = true;
          for (double e : {-half_len, 0.0, half_len}) {
            const Vec2 q = c + e * d;
            const Vec2 out = q + side * (half_w + 0.25 + 0.5 * s.sidewalk) * nrm;
            fits &= C.occ.at(q.x(), q.y()) == kCarriageway && C.occ.at(out.x(), out.y()) == kSidewalk;
          }
          if (!fits) continue;
          add_static(C, van ? kVan : kCar, C.on_ground(c), yaw + (r.bernoulli(0.5) ? 0.0 : std::numbers::pi));
          ++C.w.stats.cars;
        }
    // Moving cars in the lanes.
    const double expected = L * 1e-3 * C.cfg.moving_cars_per_km;
    int n = static_cast<int>(std::floor(expected));
    if (r.uniform() < expected - n) ++n;
    const double lane = std::min(1.7, 0.25 * 2.0 * kerb);
    for (int k = 0; k < n; ++k) {
      const int side = r.bernoulli(0.5) ? 1 : -1;
      MovingObject m;
      m.prototype = r.bernoulli(0.15) ? kVan : kCar;
      m.label = Label::kVehicle;
      for (double t = 0.0; t <= L; t += 5.0) m.path.push_back(C.on_ground(s.a + t * d + side * lane * nrm));
      if (side < 0) std::reverse(m.path.begin(), m.path.end());  // drive on the right
      if (m.path.size() < 2) continue;
      m.speed_mps = C.cfg.car_speed_mps * r.uniform(0.8, 1.2);
      m.phase_m = r.uniform(0.0, 2.0 * L);
      C.w.movers.push_back(std::move(m));
      ++C.w.stats.cars;
      ++C.w.stats.moving_cars;
    }
  }
}

void poles(Ctx& C, std::uint64_t seed) {
  if (C.cfg.pole_spacing_m <= 0.0) return;
  SplitMix r(substream(seed, kPoles));
  for (const MapStreet& s : C.streets) {
    if (s.sidewalk <= 0.0) continue;
    const Vec2 d = (s.b - s.a).normalized(), nrm(-d.y(), d.x());
    const double L = (s.b - s.a).norm();
    int side = 1;
    for (double t = r.uniform(0.0, C.cfg.pole_spacing_m); t < L; t += C.cfg.pole_spacing_m, side = -side) {
      const Vec2 p = s.a + t * d + side * (0.5 * s.width - s.sidewalk + 0.4) * nrm;
      if (C.occ.at(p.x(), p.y()) != kSidewalk || !C.occ.clear_of_buildings(p.x(), p.y(), 0.5)) continue;
      const Vec3 g = C.on_ground(p) - Vec3(0, 0, 0.1);
      if (r.bernoulli(0.7)) {  // street lamp with an arm over the road
        const double h = r.uniform(6.0, 8.0);
        add_prism(C.w.mesh, g, 0.08, h, 6, Label::kOther);
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::AngleAxisd(std::atan2(-side * nrm.y(), -side * nrm.x()), Vec3::UnitZ()).toRotationMatrix();
        T.translation() = g + Vec3(0, 0, h) + T.linear() * Vec3(0.75, 0, 0);
        add_box(C.w.mesh, T, Vec3(0.75, 0.04, 0.04), Label::kOther);
        T.translation() += T.linear() * Vec3(0.6, 0, -0.1);
        add_box(C.w.mesh, T, Vec3(0.3, 0.15, 0.08), Label::kOther);
      } else {  // sign pole
        add_prism(C.w.mesh, g, 0.04, 2.8, 6, Label::kOther);
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Vec3::UnitZ()).toRotationMatrix();
        T.translation() = g + Vec3(0, 0, 2.5);
        add_box(C.w.mesh, T, Vec3(0.02, 0.3, 0.3), Label::kOther);
      }
      ++C.w.stats.poles;
    }
  }
}

void fences(Ctx& C, std::uint64_t seed) {
  SplitMix r(substream(seed, kFences));
  constexpr double kPost = 2.5, kHeight = 1.2, kSection = 10.0;
  for (const Block& b : C.city.blocks) {
    if (b.use != BlockUse::kLots && b.use != BlockUse::kPark) continue;
    if (!r.bernoulli(C.cfg.fence_probability)) continue;
    Eigen::AlignedBox2d box = to_map(b.box, C.w.origin);
    const Vec2 lo = box.min() + Vec2(0.3, 0.3), hi = box.max() - Vec2(0.3, 0.3);
    const Vec2 corners[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
    for (int e = 0; e < 4; ++e) {
      const Vec2 a = corners[e], bb = corners[(e + 1) % 4];
      const double L = (bb - a).norm();
      const Vec2 d = (bb - a) / L;
      const double yaw = std::atan2(d.y(), d.x());
      for (double s0 = 0.0; s0 < L; s0 += kSection) {
        const double s1 = std::min(L, s0 + kSection);
        if (!r.bernoulli(0.85)) continue;  // gates and gaps
        bool clear = true;
        for (double s = s0; s <= s1; s += 1.0) {
          const Vec2 q = a + s * d;
          clear &= C.occ.clear_of_buildings(q.x(), q.y(), 0.5);
        }
        if (!clear) continue;
        for (double s = s0; s <= s1 + 1e-9; s += kPost) {
          const Vec3 g = C.on_ground(a + s * d);
          add_prism(C.w.mesh, g - Vec3(0, 0, 0.1), 0.04, kHeight + 0.1, 4, Label::kOther);
        }
        for (double z : {0.35, 1.1}) {
          const Vec2 m = a + 0.5 * (s0 + s1) * d;
          Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
          T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
          T.translation() = C.on_ground(m) + Vec3(0, 0, z);
          add_box(C.w.mesh, T, Vec3(0.5 * (s1 - s0), 0.02, 0.03), Label::kOther);
        }
        ++C.w.stats.fence_segments;
      }
    }
  }
}

}  // namespace

void add_clutter(const City& city, const std::vector<MapStreet>& streets, const Occupancy& occ,
                 const WorldConfig& cfg, std::uint64_t seed, World* world) {
  world->prototypes = {person_mesh(1.78), person_mesh(1.62), car_mesh(4.5, 1.8, 1.5), car_mesh(5.2, 2.0, 2.0)};
  Ctx C{city, streets, occ, cfg, *world, world->bounds};
  trees(C, seed);
  people(C, seed);
  cars(C, seed);
  poles(C, seed);
  fences(C, seed);
}

}  // namespace georeg::sim::detail
