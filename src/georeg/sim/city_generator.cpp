// Synthetic city generator: irregular street grid, block uses, LoD2
// buildings and a gentle-terrain DEM (DESIGN.md §7).
#include "georeg/sim/city_generator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "georeg/common/units.h"
#include "georeg/sim/sim_random.h"

namespace georeg::sim {
namespace {

using Vec2 = Eigen::Vector2d;
using Ring2 = std::vector<Vec2>;

// Independent random streams per purpose, so that e.g. changing the roof
// weights does not move the streets.
enum Stream : std::uint64_t { kStreets = 1, kBlocks = 2, kBuildings = 3, kTerrain = 4 };

double ring_signed_area(const Ring2& r) {
  double a = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec2& p = r[i];
    const Vec2& q = r[(i + 1) % r.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

/// Gentle terrain: three sinusoidal undulations of decreasing wavelength.
struct Terrain {
  double base = 0.0, relief = 0.0;
  Vec2 dir[3];
  double k[3], phase[3], amp[3];
  Terrain(const CityConfig& c, SplitMix& rng) : base(c.terrain_base_m), relief(c.terrain_relief_m) {
    const double lambda[3] = {1.0, 0.55, 0.3};
    const double a[3] = {1.0, 0.45, 0.2};
    const double norm = a[0] + a[1] + a[2];
    for (int i = 0; i < 3; ++i) {
      const double ang = rng.uniform(0.0, 2.0 * std::numbers::pi);
      dir[i] = Vec2(std::cos(ang), std::sin(ang));
      k[i] = 2.0 * std::numbers::pi / (c.terrain_wavelength_m * lambda[i]);
      phase[i] = rng.uniform(0.0, 2.0 * std::numbers::pi);
      amp[i] = a[i] / norm;
    }
  }
  double operator()(double x, double y) const {
    double z = 0.0;
    for (int i = 0; i < 3; ++i) z += amp[i] * std::sin(k[i] * (dir[i].x() * x + dir[i].y() * y) + phase[i]);
    return base + relief * z;
  }
};

void check_config(const CityConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("city config: " + what); };
  auto range = [&](double lo, double hi, const char* name) {
    if (!(lo > 0.0) || !(hi >= lo)) fail(std::string(name) + ": expected 0 < min <= max");
  };
  if (!(c.size_x_m > 0) || !(c.size_y_m > 0)) fail("size_x_m/size_y_m must be positive");
  range(c.block_min_m, c.block_max_m, "block_min_m/block_max_m");
  range(c.street_width_min_m, c.street_width_max_m, "street_width_min_m/street_width_max_m");
  range(c.lot_size_min_m, c.lot_size_max_m, "lot_size_min_m/lot_size_max_m");
  range(c.height_min_m, c.height_max_m, "height_min_m/height_max_m");
  range(c.row_depth_min_m, c.row_depth_max_m, "row_depth_min_m/row_depth_max_m");
  range(c.roof_pitch_min_deg, c.roof_pitch_max_deg, "roof_pitch_min_deg/roof_pitch_max_deg");
  range(c.mono_pitch_min_deg, c.mono_pitch_max_deg, "mono_pitch_min_deg/mono_pitch_max_deg");
  if (!(c.storey_height_m > 0)) fail("storey_height_m must be positive");
  if (!(c.dem_cell_m > 0)) fail("dem_cell_m must be positive");
  if (c.p_flat + c.p_gabled + c.p_hipped + c.p_mono_pitch <= 0) fail("roof weights p_* must not all be 0");
  if (c.square_share + c.park_share + c.perimeter_share + c.courtyard_share > 1.0 + 1e-9)
    fail("square_share + park_share + perimeter_share + courtyard_share must be <= 1");
  if (2.0 * c.sidewalk_width_m >= std::min(c.street_width_min_m, c.canyon_width_m))
    fail("sidewalk_width_m leaves no carriageway");
}

/// Street and block layout along one axis: alternating street widths and block lengths.
struct AxisLayout {
  std::vector<double> street_center, street_width;
  std::vector<bool> canyon;
  std::vector<std::pair<double, double>> blocks;  // [lo, hi] between street edges
};

AxisLayout layout_axis(double lo, double length, const CityConfig& c, SplitMix& rng) {
  AxisLayout a;
  double pos = lo;
  const double end = lo + length;
  for (;;) {
    const double w = rng.uniform(c.street_width_min_m, c.street_width_max_m);
    a.street_center.push_back(pos + 0.5 * w);
    a.street_width.push_back(w);
    a.canyon.push_back(false);
    pos += w;
    const double remaining = end - pos;
    if (remaining < c.block_min_m + c.street_width_min_m) break;
    double b = rng.uniform(c.block_min_m, c.block_max_m);
    if (remaining - b < c.block_min_m + 2.0 * c.street_width_min_m) b = remaining - c.street_width_min_m;
    b = std::min(b, remaining - c.street_width_min_m);
    a.blocks.emplace_back(pos, pos + b);
    pos += b;
  }
  return a;
}

int storeys_for(double height, double storey) { return std::max(1, static_cast<int>(std::floor(height / storey))); }

RoofShape pick_roof(const CityConfig& c, SplitMix& rng) {
  const double w[4] = {c.p_flat, c.p_gabled, c.p_hipped, c.p_mono_pitch};
  double x = rng.uniform() * (w[0] + w[1] + w[2] + w[3]);
  for (int i = 0; i < 4; ++i) {
    if (x < w[i]) return static_cast<RoofShape>(i);
    x -= w[i];
  }
  return RoofShape::kFlat;
}

struct Generator {
  const CityConfig& cfg;
  City& city;
  SplitMix rng;
  const Terrain& terrain;
  int next_id = 0;

  double ground_under(const std::vector<Ring2>& fp) const {
    double z = std::numeric_limits<double>::infinity();
    Vec2 c = Vec2::Zero();
    for (const Vec2& p : fp[0]) {
      z = std::min(z, city.dem.height_at(p.x(), p.y()));
      c += p;
    }
    c /= static_cast<double>(fp[0].size());
    z = std::min(z, city.dem.height_at(c.x(), c.y()));
    return z;
  }

  /// Height of a new building: skewed towards the low end (most buildings are low).
  double draw_height(double lo, double hi) {
    const double u = rng.uniform();
    return lo + (hi - lo) * std::pow(u, 2.0);
  }

  void add(BuildingInfo b) {
    b.id = "SIM_B" + std::to_string(next_id++);
    for (auto& p : building_polygons(b)) city.lod2.push_back(std::move(p));
    city.buildings.push_back(std::move(b));
  }

  /// A rectangle building (centre, axis angle, length along the axis, width across).
  void rect_building(const Vec2& c, double angle, double length, double width, double height_lo, double height_hi,
                     RoofShape roof) {
    const Vec2 u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
    const double a = 0.5 * length, w = 0.5 * width;
    BuildingInfo b;
    b.roof = roof;
    b.footprint = {{c - a * u - w * v, c + a * u - w * v, c + a * u + w * v, c - a * u + w * v}};
    b.ground_z = ground_under(b.footprint);
    const double h = draw_height(height_lo, height_hi);
    const double span = std::min(length, width);
    if (roof == RoofShape::kFlat) {
      b.storeys = storeys_for(h, cfg.storey_height_m);
      b.eave_z = b.top_z = b.ground_z + h;
    } else {
      const bool mono = roof == RoofShape::kMonoPitch;
      const double pitch =
          mono ? rng.uniform(cfg.mono_pitch_min_deg, cfg.mono_pitch_max_deg) : rng.uniform(cfg.roof_pitch_min_deg, cfg.roof_pitch_max_deg);
      const double rise = (mono ? span : 0.5 * span) * std::tan(pitch * kRadPerDeg);
      double eave = std::max(h - rise, cfg.storey_height_m);
      eave = cfg.storey_height_m * std::max(1.0, std::round(eave / cfg.storey_height_m));
      double top = eave + rise;
      if (top > cfg.height_max_m) {  // keep within the configured range: fewer storeys
        eave = std::max(cfg.storey_height_m, eave - cfg.storey_height_m * std::ceil((top - cfg.height_max_m) / cfg.storey_height_m));
        top = eave + rise;
      }
      b.storeys = storeys_for(eave + 0.01, cfg.storey_height_m);
      b.eave_z = b.ground_z + eave;
      b.top_z = b.ground_z + top;
    }
    add(std::move(b));
  }

  void flat_polygon_building(std::vector<Ring2> fp, double height_lo, double height_hi) {
    BuildingInfo b;
    b.roof = RoofShape::kFlat;
    if (ring_signed_area(fp[0]) < 0) std::reverse(fp[0].begin(), fp[0].end());
    for (std::size_t i = 1; i < fp.size(); ++i)
      if (ring_signed_area(fp[i]) > 0) std::reverse(fp[i].begin(), fp[i].end());
    b.footprint = std::move(fp);
    b.ground_z = ground_under(b.footprint);
    const double h = draw_height(height_lo, height_hi);
    b.storeys = storeys_for(h, cfg.storey_height_m);
    b.eave_z = b.top_z = b.ground_z + h;
    add(std::move(b));
  }

  // ---- block uses ---------------------------------------------------------
  void lots(const Eigen::AlignedBox2d& box) {
    const Vec2 size = box.sizes();
    const int nx = std::max(1, static_cast<int>(size.x() / rng.uniform(cfg.lot_size_min_m, cfg.lot_size_max_m)));
    const int ny = std::max(1, static_cast<int>(size.y() / rng.uniform(cfg.lot_size_min_m, cfg.lot_size_max_m)));
    const double lx = size.x() / nx, ly = size.y() / ny;
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        if (!rng.bernoulli(cfg.lot_fill_probability)) continue;
        const Vec2 lo = box.min() + Vec2(ix * lx, iy * ly);
        // Setback from every lot edge (>= 1 m so neighbours never touch).
        const double s[4] = {rng.uniform(1.0, std::max(1.0, cfg.setback_max_m)), rng.uniform(1.0, std::max(1.0, cfg.setback_max_m)),
                             rng.uniform(1.0, std::max(1.0, cfg.setback_max_m)), rng.uniform(1.0, std::max(1.0, cfg.setback_max_m))};
        const double x0 = lo.x() + s[0], x1 = lo.x() + lx - s[1], y0 = lo.y() + s[2], y1 = lo.y() + ly - s[3];
        const double w = x1 - x0, h = y1 - y0;
        if (w < 6.0 || h < 6.0) continue;
        const double shape = rng.uniform();
        const Vec2 c(0.5 * (x0 + x1), 0.5 * (y0 + y1));
        const double rot = rng.uniform(-cfg.rotation_max_deg, cfg.rotation_max_deg) * kRadPerDeg;
        const double grow = std::abs(std::cos(rot)) + std::abs(std::sin(rot));  // a rotated square's bbox growth
        if (shape < cfg.p_l_shape && w >= 14.0 && h >= 14.0) {
          const double fw = rng.uniform(0.4, 0.6), fh = rng.uniform(0.4, 0.6);
          Ring2 r = {{x0, y0}, {x1, y0}, {x1, y0 + fh * h}, {x0 + fw * w, y0 + fh * h}, {x0 + fw * w, y1}, {x0, y1}};
          rotate(r, c, rot, grow);
          flat_polygon_building({r}, cfg.height_min_m, std::min(cfg.height_max_m, 24.0));
        } else if (shape < cfg.p_l_shape + cfg.p_u_shape && w >= 20.0 && h >= 14.0) {
          const double arm = rng.uniform(0.28, 0.36) * w, notch = rng.uniform(0.4, 0.6) * h;
          Ring2 r = {{x0, y0}, {x1, y0}, {x1, y1}, {x1 - arm, y1}, {x1 - arm, y1 - notch},
                     {x0 + arm, y1 - notch}, {x0 + arm, y1}, {x0, y1}};
          rotate(r, c, rot, grow);
          flat_polygon_building({r}, cfg.height_min_m, std::min(cfg.height_max_m, 24.0));
        } else {
          const double fx = rng.uniform(0.7, 1.0), fy = rng.uniform(0.7, 1.0);
          const double L = fx * w / grow, Wd = fy * h / grow;
          rect_building(c, rot, L, Wd, cfg.height_min_m, cfg.height_max_m, pick_roof(cfg, rng));
        }
      }
  }

  static void rotate(Ring2& r, const Vec2& c, double ang, double grow) {
    const Eigen::Rotation2Dd R(ang);
    for (Vec2& p : r) p = c + R * ((p - c) / grow);
  }

  void perimeter(const Eigen::AlignedBox2d& box, bool tall) {
    const double d = rng.uniform(cfg.row_depth_min_m, cfg.row_depth_max_m);
    const double x0 = box.min().x(), y0 = box.min().y(), x1 = box.max().x(), y1 = box.max().y();
    if (x1 - x0 < 2 * d + 8.0 || y1 - y0 < 2 * d + 8.0) {
      lots(box);
      return;
    }
    const double hlo = tall ? std::max(cfg.canyon_height_min_m, cfg.height_min_m) : cfg.height_min_m;
    const double hhi = tall ? cfg.height_max_m : std::min(cfg.height_max_m, 22.0);
    // Rows: south and north span the block, west and east fit between them.
    row(Vec2(x0, y0 + 0.5 * d), Vec2(x1, y0 + 0.5 * d), d, hlo, hhi);
    row(Vec2(x0, y1 - 0.5 * d), Vec2(x1, y1 - 0.5 * d), d, hlo, hhi);
    row(Vec2(x0 + 0.5 * d, y0 + d), Vec2(x0 + 0.5 * d, y1 - d), d, hlo, hhi);
    row(Vec2(x1 - 0.5 * d, y0 + d), Vec2(x1 - 0.5 * d, y1 - d), d, hlo, hhi);
  }

  /// Row buildings along the segment a-b (depth d across it), each at least d long
  /// so that pitched roofs get their ridge parallel to the street.
  void row(const Vec2& a, const Vec2& b, double d, double hlo, double hhi) {
    const double L = (b - a).norm();
    const Vec2 u = (b - a) / L;
    const double angle = std::atan2(u.y(), u.x());
    const double wmin = std::max(d, 10.0), wmax = std::max(wmin + 1.0, 25.0);
    double s = 0.0;
    while (s < L - 1e-6) {
      double w = rng.uniform(wmin, wmax);
      if (L - s - w < wmin) w = L - s;
      const Vec2 c = a + (s + 0.5 * w) * u;
      RoofShape roof = pick_roof(cfg, rng);
      if (w < d + 0.5 && roof != RoofShape::kFlat) roof = RoofShape::kFlat;  // ridge would run across the row
      rect_building(c, angle, w, d, hlo, hhi, roof);
      s += w;
    }
  }

  void courtyard(const Eigen::AlignedBox2d& box) {
    const double s = rng.uniform(0.0, std::min(3.0, cfg.setback_max_m));
    const double d = rng.uniform(cfg.row_depth_min_m, cfg.row_depth_max_m);
    const double x0 = box.min().x() + s, y0 = box.min().y() + s, x1 = box.max().x() - s, y1 = box.max().y() - s;
    if (x1 - x0 < 2 * d + 8.0 || y1 - y0 < 2 * d + 8.0) {
      lots(box);
      return;
    }
    Ring2 outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    Ring2 hole = {{x0 + d, y0 + d}, {x0 + d, y1 - d}, {x1 - d, y1 - d}, {x1 - d, y0 + d}};
    flat_polygon_building({outer, hole}, std::max(cfg.height_min_m, 6.0), std::min(cfg.height_max_m, 25.0));
  }
};

}  // namespace

const char* roof_shape_name(RoofShape r) {
  switch (r) {
    case RoofShape::kFlat: return "flat";
    case RoofShape::kGabled: return "gabled";
    case RoofShape::kHipped: return "hipped";
    case RoofShape::kMonoPitch: return "mono-pitch";
  }
  return "invalid";
}

const char* block_use_name(BlockUse u) {
  switch (u) {
    case BlockUse::kLots: return "lots";
    case BlockUse::kPerimeter: return "perimeter";
    case BlockUse::kCourtyard: return "courtyard";
    case BlockUse::kSquare: return "square";
    case BlockUse::kPark: return "park";
  }
  return "invalid";
}

CityConfig city_preset(const std::string& name) {
  CityConfig c;
  if (name == "campus") return c;
  if (name == "canyon") {
    c.canyon_streets = 2;
    c.perimeter_share = 0.6;
    c.courtyard_share = 0.15;
    c.square_share = 0.05;
    c.park_share = 0.03;
    c.height_min_m = 8.0;
    c.lot_fill_probability = 0.95;
    return c;
  }
  if (name == "vegetation") {
    c.canyon_streets = 0;
    c.perimeter_share = 0.0;
    c.courtyard_share = 0.0;
    c.square_share = 0.0;
    c.park_share = 0.7;
    c.lot_fill_probability = 0.3;
    c.lot_size_min_m = 25.0;
    c.lot_size_max_m = 45.0;
    c.height_max_m = 12.0;
    c.block_min_m = 70.0;
    c.block_max_m = 140.0;
    return c;
  }
  throw std::invalid_argument("unknown city preset '" + name + "' (expected campus, canyon or vegetation)");
}

std::vector<model::Polygon> building_polygons(const BuildingInfo& b) {
  using model::Polygon;
  using model::SurfaceType;
  std::vector<Polygon> out;
  int n_wall = 0, n_roof = 0, n_ground = 0;
  auto poly = [&](SurfaceType t, std::vector<std::vector<Eigen::Vector3d>> rings) {
    Polygon p;
    p.building = b.id;
    p.type = t;
    const char* tag = t == SurfaceType::kWall ? "wall" : t == SurfaceType::kRoof ? "roof" : "ground";
    int& n = t == SurfaceType::kWall ? n_wall : t == SurfaceType::kRoof ? n_roof : n_ground;
    p.id = b.id + "_" + tag + std::to_string(n++);
    // Drop repeated vertices (a hipped roof whose ridge shrank to a point).
    for (auto& r : rings) {
      std::vector<Eigen::Vector3d> clean;
      for (const auto& v : r)
        if (clean.empty() || (v - clean.back()).norm() > 1e-9) clean.push_back(v);
      while (clean.size() > 1 && (clean.front() - clean.back()).norm() <= 1e-9) clean.pop_back();
      r = std::move(clean);
    }
    p.rings = std::move(rings);
    out.push_back(std::move(p));
  };
  auto at = [](const Vec2& p, double z) { return Eigen::Vector3d(p.x(), p.y(), z); };
  if (b.footprint.empty() || b.footprint[0].size() < 3) throw std::invalid_argument("building " + b.id + ": empty footprint");
  const double g = b.ground_z, e = b.eave_z, t = b.top_z;

  // Ground surface: normal down (rings reversed).
  {
    std::vector<std::vector<Eigen::Vector3d>> rings;
    for (const Ring2& r : b.footprint) {
      std::vector<Eigen::Vector3d> ring;
      for (auto it = r.rbegin(); it != r.rend(); ++it) ring.push_back(at(*it, g));
      rings.push_back(std::move(ring));
    }
    poly(SurfaceType::kGround, std::move(rings));
  }

  if (b.roof == RoofShape::kFlat) {
    std::vector<std::vector<Eigen::Vector3d>> roof;
    for (const Ring2& r : b.footprint) {
      std::vector<Eigen::Vector3d> ring;
      for (const Vec2& p : r) ring.push_back(at(p, t));
      roof.push_back(std::move(ring));
      for (std::size_t i = 0; i < r.size(); ++i) {
        const Vec2& p = r[i];
        const Vec2& q = r[(i + 1) % r.size()];
        poly(SurfaceType::kWall, {{at(p, g), at(q, g), at(q, t), at(p, t)}});
      }
    }
    poly(SurfaceType::kRoof, std::move(roof));
    return out;
  }

  // Pitched roofs: rectangle P0..P3 (CCW), long axis u along P0->P1 or P1->P2.
  if (b.footprint.size() != 1 || b.footprint[0].size() != 4)
    throw std::invalid_argument("building " + b.id + ": a pitched roof needs a rectangular footprint");
  Ring2 P = b.footprint[0];
  if ((P[1] - P[0]).norm() < (P[2] - P[1]).norm()) std::rotate(P.begin(), P.begin() + 1, P.end());
  // Now P0->P1 is a long side; v points from the P0P1 side to the P2P3 side.
  const Vec2 mid01 = 0.5 * (P[0] + P[1]), mid23 = 0.5 * (P[2] + P[3]);
  const Vec2 ridge_dir = (P[1] - P[0]).normalized();
  const double half_len = 0.5 * (P[1] - P[0]).norm(), half_w = 0.5 * (P[2] - P[1]).norm();
  const Vec2 c = 0.5 * (mid01 + mid23);
  if (b.roof == RoofShape::kGabled || b.roof == RoofShape::kHipped) {
    const double inset = b.roof == RoofShape::kHipped ? std::min(half_w, half_len) : 0.0;
    const Vec2 r0 = c - (half_len - inset) * ridge_dir, r1 = c + (half_len - inset) * ridge_dir;
    // Long walls up to the eaves.
    poly(SurfaceType::kWall, {{at(P[0], g), at(P[1], g), at(P[1], e), at(P[0], e)}});
    poly(SurfaceType::kWall, {{at(P[2], g), at(P[3], g), at(P[3], e), at(P[2], e)}});
    if (b.roof == RoofShape::kGabled) {
      poly(SurfaceType::kWall, {{at(P[1], g), at(P[2], g), at(P[2], e), at(r1, t), at(P[1], e)}});
      poly(SurfaceType::kWall, {{at(P[3], g), at(P[0], g), at(P[0], e), at(r0, t), at(P[3], e)}});
    } else {
      poly(SurfaceType::kWall, {{at(P[1], g), at(P[2], g), at(P[2], e), at(P[1], e)}});
      poly(SurfaceType::kWall, {{at(P[3], g), at(P[0], g), at(P[0], e), at(P[3], e)}});
      poly(SurfaceType::kRoof, {{at(P[1], e), at(P[2], e), at(r1, t)}});
      poly(SurfaceType::kRoof, {{at(P[3], e), at(P[0], e), at(r0, t)}});
    }
    poly(SurfaceType::kRoof, {{at(P[0], e), at(P[1], e), at(r1, t), at(r0, t)}});
    poly(SurfaceType::kRoof, {{at(P[2], e), at(P[3], e), at(r0, t), at(r1, t)}});
    return out;
  }
  // Mono-pitch: low along P0P1, high along P2P3.
  poly(SurfaceType::kWall, {{at(P[0], g), at(P[1], g), at(P[1], e), at(P[0], e)}});
  poly(SurfaceType::kWall, {{at(P[1], g), at(P[2], g), at(P[2], t), at(P[1], e)}});
  poly(SurfaceType::kWall, {{at(P[2], g), at(P[3], g), at(P[3], t), at(P[2], t)}});
  poly(SurfaceType::kWall, {{at(P[3], g), at(P[0], g), at(P[0], e), at(P[3], t)}});
  poly(SurfaceType::kRoof, {{at(P[0], e), at(P[1], e), at(P[2], t), at(P[3], t)}});
  return out;
}

City generate_city(const CityConfig& cfg, std::uint64_t seed) {
  check_config(cfg);
  City city;
  city.crs = cfg.crs;
  city.seed = seed;
  city.synthetic = true;
  city.storey_height_m = cfg.storey_height_m;
  const Vec2 lower_left(cfg.center_e - 0.5 * cfg.size_x_m, cfg.center_n - 0.5 * cfg.size_y_m);
  city.bounds = Eigen::AlignedBox2d(lower_left, lower_left + Vec2(cfg.size_x_m, cfg.size_y_m));
  city.origin = Eigen::Vector3d(std::floor(lower_left.x() / cfg.origin_rounding_m) * cfg.origin_rounding_m,
                                std::floor(lower_left.y() / cfg.origin_rounding_m) * cfg.origin_rounding_m, 0.0);

  // DEM: the terrain sampled at cell centres, north-up.
  SplitMix terrain_rng(substream(seed, kTerrain));
  const Terrain terrain(cfg, terrain_rng);
  {
    model::Dem& d = city.dem;
    d.source = "synthetic";
    d.cell_x = d.cell_y = cfg.dem_cell_m;
    d.x_min = std::floor((city.bounds.min().x() - cfg.dem_margin_m) / cfg.dem_cell_m) * cfg.dem_cell_m;
    d.y_max = std::ceil((city.bounds.max().y() + cfg.dem_margin_m) / cfg.dem_cell_m) * cfg.dem_cell_m;
    d.cols = static_cast<int>(std::ceil((city.bounds.max().x() + cfg.dem_margin_m - d.x_min) / cfg.dem_cell_m));
    d.rows = static_cast<int>(std::ceil((d.y_max - (city.bounds.min().y() - cfg.dem_margin_m)) / cfg.dem_cell_m));
    d.z.resize(static_cast<std::size_t>(d.cols) * static_cast<std::size_t>(d.rows));
    for (int r = 0; r < d.rows; ++r)
      for (int c = 0; c < d.cols; ++c) d.at(c, r) = static_cast<float>(terrain(d.center_x(c), d.center_y(r)));
    double zmin = std::numeric_limits<double>::infinity();
    for (float z : d.z) zmin = std::min<double>(zmin, z);
    city.origin.z() = std::floor(zmin / cfg.origin_rounding_m) * cfg.origin_rounding_m;
  }

  // Streets.
  SplitMix street_rng(substream(seed, kStreets));
  AxisLayout ax = layout_axis(lower_left.x(), cfg.size_x_m, cfg, street_rng);
  AxisLayout ay = layout_axis(lower_left.y(), cfg.size_y_m, cfg, street_rng);
  // Canyons: interior streets, alternating N-S and E-W, narrowed to canyon_width_m
  // (the blocks keep their edges; the street shrinks around its centre line).
  for (int k = 0; k < cfg.canyon_streets; ++k) {
    AxisLayout& a = (k % 2 == 0) ? ax : ay;
    const int n = static_cast<int>(a.street_center.size());
    if (n < 3) continue;
    std::vector<int> free;
    for (int i = 1; i + 1 < n; ++i)
      if (!a.canyon[static_cast<std::size_t>(i)]) free.push_back(i);
    if (free.empty()) continue;
    const int i = free[static_cast<std::size_t>(street_rng.index(static_cast<int>(free.size())))];
    a.canyon[static_cast<std::size_t>(i)] = true;
    const double w = std::min(cfg.canyon_width_m, a.street_width[static_cast<std::size_t>(i)]);
    // Blocks beside the canyon grow so that the facades line the narrower street.
    const double grow = 0.5 * (a.street_width[static_cast<std::size_t>(i)] - w);
    a.street_width[static_cast<std::size_t>(i)] = w;
    a.blocks[static_cast<std::size_t>(i - 1)].second += grow;
    a.blocks[static_cast<std::size_t>(i)].first -= grow;
  }
  const double x_lo = lower_left.x(), x_hi = lower_left.x() + cfg.size_x_m;
  const double y_lo = lower_left.y(), y_hi = lower_left.y() + cfg.size_y_m;
  for (std::size_t i = 0; i < ax.street_center.size(); ++i)
    city.streets.push_back({Vec2(ax.street_center[i], y_lo), Vec2(ax.street_center[i], y_hi), ax.street_width[i],
                            cfg.sidewalk_width_m, static_cast<bool>(ax.canyon[i])});
  for (std::size_t i = 0; i < ay.street_center.size(); ++i)
    city.streets.push_back({Vec2(x_lo, ay.street_center[i]), Vec2(x_hi, ay.street_center[i]), ay.street_width[i],
                            cfg.sidewalk_width_m, static_cast<bool>(ay.canyon[i])});

  // Blocks and buildings.
  SplitMix block_rng(substream(seed, kBlocks));
  Generator gen{cfg, city, SplitMix(substream(seed, kBuildings)), terrain};
  for (std::size_t by = 0; by < ay.blocks.size(); ++by)
    for (std::size_t bx = 0; bx < ax.blocks.size(); ++bx) {
      Block blk;
      blk.box = Eigen::AlignedBox2d(Vec2(ax.blocks[bx].first, ay.blocks[by].first),
                                    Vec2(ax.blocks[bx].second, ay.blocks[by].second));
      const bool canyon_side = ax.canyon[bx] || ax.canyon[bx + 1] || ay.canyon[by] || ay.canyon[by + 1];
      const double u = block_rng.uniform();
      if (canyon_side) {
        blk.use = BlockUse::kPerimeter;
      } else if (u < cfg.square_share) {
        blk.use = BlockUse::kSquare;
      } else if (u < cfg.square_share + cfg.park_share) {
        blk.use = BlockUse::kPark;
      } else if (u < cfg.square_share + cfg.park_share + cfg.perimeter_share) {
        blk.use = BlockUse::kPerimeter;
      } else if (u < cfg.square_share + cfg.park_share + cfg.perimeter_share + cfg.courtyard_share) {
        blk.use = BlockUse::kCourtyard;
      } else {
        blk.use = BlockUse::kLots;
      }
      switch (blk.use) {
        case BlockUse::kLots: gen.lots(blk.box); break;
        case BlockUse::kPerimeter: gen.perimeter(blk.box, canyon_side); break;
        case BlockUse::kCourtyard: gen.courtyard(blk.box); break;
        case BlockUse::kSquare:
        case BlockUse::kPark: break;
      }
      city.blocks.push_back(blk);
    }
  return city;
}

}  // namespace georeg::sim
