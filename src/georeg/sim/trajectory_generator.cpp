#include "georeg/sim/trajectory_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/common/units.h"
#include "georeg/sim/gauss_markov.h"
#include "georeg/sim/world_detail.h"

namespace georeg::sim {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kStep = 0.01;       // internal sampling of the time law [s]
constexpr double kPathDs = 0.05;     // dense path spacing [m]
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double v, int prec = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(prec);
  s << v;
  return s.str();
}
std::string fmt_xyz(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << '(' << p.x() << ", " << p.y() << ", " << p.z() << ')';
  return s.str();
}
double wrap_pi(double a) { return std::remainder(a, 2.0 * kPi); }
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
}  // namespace

// ---------------------------------------------------------------------------
// TrueTrajectory
// ---------------------------------------------------------------------------

double TrueTrajectory::clamp(double t) const { return std::clamp(t, t_begin(), t_end()); }

TrueState TrueTrajectory::state(double t) const {
  TrueState s;
  s.t = t;
  const double tc = clamp(t);
  const geometry::SE3d T = spline_.pose(tc);
  s.p_map = T.t;
  s.q_map_body = T.q;
  s.v_map = spline_.linear_velocity_world(tc);
  s.a_map = spline_.linear_acceleration_world(tc);
  s.omega_body = spline_.angular_velocity_body(tc);
  return s;
}

Eigen::Isometry3d TrueTrajectory::pose(double t) const {
  const geometry::SE3d T = spline_.pose(clamp(t));
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = T.q.toRotationMatrix();
  iso.translation() = T.t;
  return iso;
}

sensors::Trajectory TrueTrajectory::sample(double rate_hz) const {
  sensors::Trajectory out;
  const auto n = static_cast<std::size_t>(std::floor(duration() * rate_hz + 1e-9)) + 1;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = t_begin() + static_cast<double>(k) / rate_hz;
    const geometry::SE3d T = spline_.pose(clamp(t));
    out.push_back({t, T.t, T.q});
  }
  return out;
}

// ---------------------------------------------------------------------------
// Route planning on a grid of free space (auto route)
// ---------------------------------------------------------------------------

namespace {

struct FreeGrid {
  double x0 = 0, y0 = 0, cell = 1;
  int nx = 0, ny = 0;
  std::vector<float> dist;  // distance to the nearest blocked cell [m]
  std::vector<float> building_dist;  // distance to the nearest building footprint [m]; empty = none given
  std::vector<int> component;

  std::size_t idx(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx + ix; }
  Eigen::Vector2d centre(int ix, int iy) const { return {x0 + (ix + 0.5) * cell, y0 + (iy + 0.5) * cell}; }
  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
  std::pair<int, int> cell_of(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - x0) / cell)), static_cast<int>(std::floor((p.y() - y0) / cell))};
  }
  float dist_at(const Eigen::Vector2d& p) const {
    const auto [ix, iy] = cell_of(p);
    return inside(ix, iy) ? dist[idx(ix, iy)] : 0.0f;
  }
};

// Exact 1D squared distance transform (Felzenszwalb & Huttenlocher 2012).
void edt_1d(const std::vector<double>& f, std::vector<double>& d, int n, std::vector<int>& v,
            std::vector<double>& z) {
  const auto intersect = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = intersect(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

/// Distance from every cell centre to the nearest marked cell [m]; with
/// `border_marked` the cells just outside the grid count as marked.
std::vector<float> distance_field(const FreeGrid& g, const std::vector<char>& blocked, bool border_marked) {
  const double big = 1e12;
  const double border = border_marked ? 0.0 : big;
  const int nx = g.nx, ny = g.ny;
  std::vector<double> grid(static_cast<std::size_t>(nx) * ny);
  for (std::size_t i = 0; i < grid.size(); ++i) grid[i] = blocked[i] ? 0.0 : big;
  const int n = std::max(nx, ny) + 2;
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  // Rows, with a blocked cell just outside each end (the border).
  for (int iy = 0; iy < ny; ++iy) {
    f[0] = border;
    for (int ix = 0; ix < nx; ++ix) f[ix + 1] = grid[g.idx(ix, iy)];
    f[nx + 1] = border;
    edt_1d(f, d, nx + 2, v, z);
    for (int ix = 0; ix < nx; ++ix) grid[g.idx(ix, iy)] = d[ix + 1];
  }
  for (int ix = 0; ix < nx; ++ix) {
    f[0] = border;
    for (int iy = 0; iy < ny; ++iy) f[iy + 1] = grid[g.idx(ix, iy)];
    f[ny + 1] = border;
    edt_1d(f, d, ny + 2, v, z);
    for (int iy = 0; iy < ny; ++iy) grid[g.idx(ix, iy)] = d[iy + 1];
  }
  std::vector<float> out(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) out[i] = static_cast<float>(std::sqrt(grid[i]) * g.cell);
  return out;
}

/// Distance from every cell to the nearest cell whose centre lies inside a
/// building footprint [m] (empty without footprints).
std::vector<float> building_distance(const FreeGrid& g, const std::vector<std::vector<Eigen::Vector2d>>& rings) {
  if (rings.empty()) return {};
  std::vector<char> inside(static_cast<std::size_t>(g.nx) * g.ny, 0);
  for (const auto& ring : rings) {
    if (ring.size() < 3) continue;
    Eigen::AlignedBox2d box;
    for (const auto& p : ring) box.extend(p);
    const auto [x0, y0] = g.cell_of(box.min());
    const auto [x1, y1] = g.cell_of(box.max());
    for (int iy = std::max(0, y0); iy <= std::min(g.ny - 1, y1); ++iy)
      for (int ix = std::max(0, x0); ix <= std::min(g.nx - 1, x1); ++ix)
        if (detail::point_in_ring(ring, g.centre(ix, iy))) inside[g.idx(ix, iy)] = 1;
  }
  return distance_field(g, inside, false);
}

/// Blocks every cell that a triangle reaching higher than `max_obstacle`
/// above the ground touches: its edges sampled at a quarter cell (vertical
/// walls, poles, arms project to lines) and the cell centres inside its
/// footprint (large roof or slab triangles).
void block_mesh_cells(const FreeGrid& g, const Mesh& mesh, const FlightEnvironment& env, double max_obstacle,
                      std::vector<char>& blocked) {
  const auto mark = [&](const Eigen::Vector2d& p) {
    const auto [ix, iy] = g.cell_of(p);
    if (g.inside(ix, iy)) blocked[g.idx(ix, iy)] = 1;
  };
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    Eigen::Vector2d v[3];
    bool high = false;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& q = mesh.vertices[static_cast<std::size_t>(tri[k])];
      v[k] = q.head<2>().cast<double>();
      high = high || q.z() - env.ground_z(v[k].x(), v[k].y()) > max_obstacle;
    }
    if (!high) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = v[k], b = v[(k + 1) % 3];
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.25 * g.cell))));
      for (int i = 0; i <= n; ++i) mark(a + (b - a) * (static_cast<double>(i) / n));
    }
    const double area2 = (v[1] - v[0]).x() * (v[2] - v[0]).y() - (v[1] - v[0]).y() * (v[2] - v[0]).x();
    if (std::abs(area2) < g.cell * g.cell) continue;  // thin in plan view: the edges covered it
    Eigen::AlignedBox2d box;
    for (const auto& p : v) box.extend(p);
    const auto [x0, y0] = g.cell_of(box.min());
    const auto [x1, y1] = g.cell_of(box.max());
    for (int iy = std::max(0, y0); iy <= std::min(g.ny - 1, y1); ++iy)
      for (int ix = std::max(0, x0); ix <= std::min(g.nx - 1, x1); ++ix) {
        const Eigen::Vector2d c = g.centre(ix, iy);
        double w[3];
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector2d e = v[(k + 1) % 3] - v[k], d = c - v[k];
          w[k] = (e.x() * d.y() - e.y() * d.x()) * area2;
        }
        if (w[0] >= 0.0 && w[1] >= 0.0 && w[2] >= 0.0) blocked[g.idx(ix, iy)] = 1;
      }
  }
}

FreeGrid build_free_grid(const FlightConfig& c, const FlightEnvironment& env, double fly_agl_min) {
  FreeGrid g;
  g.cell = c.plan_cell_m;
  g.x0 = env.bounds.min().x();
  g.y0 = env.bounds.min().y();
  g.nx = std::max(1, static_cast<int>(std::floor(env.bounds.sizes().x() / g.cell)));
  g.ny = std::max(1, static_cast<int>(std::floor(env.bounds.sizes().y() / g.cell)));
  std::vector<char> blocked(static_cast<std::size_t>(g.nx) * g.ny, 0);
  // An obstacle blocks a cell when it reaches up to min_clearance below the
  // lowest flight height.
  const double max_obstacle = fly_agl_min - c.limits.min_clearance_m;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const Eigen::Vector2d p = g.centre(ix, iy);
      const double h = env.top_z(p.x(), p.y()) - env.ground_z(p.x(), p.y());
      blocked[g.idx(ix, iy)] = h > max_obstacle ? 1 : 0;
    }
  if (env.obstacle_mesh) block_mesh_cells(g, *env.obstacle_mesh, env, max_obstacle, blocked);
  g.dist = distance_field(g, blocked, true);
  g.building_dist = building_distance(g, env.building_footprints);
  return g;
}

/// Labels 4-connected components of cells with dist >= r; returns the label of the largest (-1: none).
int label_components(FreeGrid& g, double r) {
  g.component.assign(g.dist.size(), -1);
  int best = -1;
  std::size_t best_size = 0;
  int label = 0;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < g.dist.size(); ++start) {
    if (g.component[start] >= 0 || g.dist[start] < r) continue;
    std::size_t size = 0;
    stack.push_back(start);
    g.component[start] = label;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++size;
      const int ix = static_cast<int>(i % g.nx), iy = static_cast<int>(i / g.nx);
      const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& o : nb) {
        const int jx = ix + o[0], jy = iy + o[1];
        if (!g.inside(jx, jy)) continue;
        const std::size_t j = g.idx(jx, jy);
        if (g.component[j] >= 0 || g.dist[j] < r) continue;
        g.component[j] = label;
        stack.push_back(j);
      }
    }
    if (size > best_size) {
      best_size = size;
      best = label;
    }
    ++label;
  }
  return best;
}

/// The cell of component `comp` nearest to p; with max_building_m > 0 and
/// footprints, among the cells at most that far from a building (any cell of
/// the component when none is).
std::size_t nearest_in_component(const FreeGrid& g, int comp, const Eigen::Vector2d& p, double max_building_m = 0.0) {
  const bool near_buildings = max_building_m > 0.0 && !g.building_dist.empty();
  std::size_t best = 0;
  double best_d = kInf;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t i = g.idx(ix, iy);
      if (g.component[i] != comp) continue;
      if (near_buildings && g.building_dist[i] > max_building_m) continue;
      const double d = (g.centre(ix, iy) - p).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
  if (near_buildings && best_d == kInf) return nearest_in_component(g, comp, p);
  return best;
}

/// A* on 8-connected cells of one component; cost grows near obstacles so the
/// route keeps to the middle of streets.
/// With footprints, a cell farther than max_building_m from every building
/// costs far_weight more per max_building_m beyond it (the loop keeps to
/// the buildings it maps).
std::vector<std::size_t> astar(const FreeGrid& g, int comp, std::size_t from, std::size_t to, double r_pref,
                               double weight, double max_building_m, double far_weight) {
  const bool near_buildings = max_building_m > 0.0 && !g.building_dist.empty();
  const std::size_t n = g.dist.size();
  std::vector<double> cost(n, kInf);
  std::vector<std::size_t> parent(n, n);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const auto h = [&](std::size_t i) {
    return (g.centre(static_cast<int>(i % g.nx), static_cast<int>(i / g.nx)) -
            g.centre(static_cast<int>(to % g.nx), static_cast<int>(to / g.nx)))
        .norm();
  };
  cost[from] = 0.0;
  open.push({h(from), from});
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (i == to) break;
    if (f - h(i) > cost[i] + 1e-9) continue;
    const int ix = static_cast<int>(i % g.nx), iy = static_cast<int>(i / g.nx);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int jx = ix + dx, jy = iy + dy;
        if (!g.inside(jx, jy)) continue;
        const std::size_t j = g.idx(jx, jy);
        if (g.component[j] != comp) continue;
        const double len = g.cell * ((dx != 0 && dy != 0) ? std::numbers::sqrt2 : 1.0);
        const double near = std::max(0.0, (r_pref - g.dist[j]) / r_pref);
        const double far =
            near_buildings ? std::max(0.0, (g.building_dist[j] - max_building_m) / max_building_m) : 0.0;
        const double c = cost[i] + len * (1.0 + weight * near + far_weight * far);
        if (c < cost[j]) {
          cost[j] = c;
          parent[j] = i;
          open.push({c + h(j), j});
        }
      }
  }
  std::vector<std::size_t> path;
  if (parent[to] == n && to != from) return path;
  for (std::size_t i = to; i != from; i = parent[i]) path.push_back(i);
  path.push_back(from);
  std::reverse(path.begin(), path.end());
  return path;
}

bool line_free(const FreeGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.25 * g.cell))));
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
    if (g.dist_at(p) < r) return false;
  }
  return true;
}

/// Greedy line-of-sight simplification of a cell path.
std::vector<Eigen::Vector2d> simplify(const FreeGrid& g, const std::vector<Eigen::Vector2d>& pts, double r) {
  std::vector<Eigen::Vector2d> out;
  if (pts.empty()) return out;
  std::size_t i = 0;
  out.push_back(pts[0]);
  while (i + 1 < pts.size()) {
    std::size_t j = i + 1;
    while (j + 1 < pts.size() && line_free(g, pts[i], pts[j + 1], r)) ++j;
    out.push_back(pts[j]);
    i = j;
  }
  return out;
}

Route plan_auto_route(const FlightConfig& c, const FlightEnvironment& env, Rng& rng, const std::string& source) {
  const FlightLimits& L = c.limits;
  const double agl_min = std::max(L.min_height_agl_m, c.height_agl_m - c.height_variation_m);
  // Distances are measured between cell centres: an obstacle may reach half a
  // cell diagonal closer than its cell's centre.
  const double r_req = L.min_clearance_m + c.clearance_margin_m + 0.5 * std::numbers::sqrt2 * c.plan_cell_m;
  FreeGrid g = build_free_grid(c, env, agl_min);
  const int comp = label_components(g, r_req);
  if (comp < 0)
    throw InputError(source, InputError::field("flight.height_agl_m"),
                     "no free space to fly at " + fmt(agl_min) + " m above ground with " + fmt(r_req) +
                         " m clearance (min_clearance_m + clearance_margin_m) inside the city bounds");

  // Loop anchors on an ellipse around the centre of the loop area, snapped into free space.
  const Eigen::AlignedBox2d& area = env.loop_area.isEmpty() ? env.bounds : env.loop_area;
  const Eigen::Vector2d centre = area.center();
  const Eigen::Vector2d half = 0.5 * area.sizes() * c.loop_radius_fraction;
  const double phase = rng.uniform(0.0, 2.0 * kPi);
  std::vector<std::size_t> anchors;
  for (int k = 0; k < c.loop_anchors; ++k) {
    const double a = phase + 2.0 * kPi * k / c.loop_anchors;
    const double s = rng.uniform(0.8, 1.15);
    const Eigen::Vector2d p = centre + Eigen::Vector2d(half.x() * std::cos(a), half.y() * std::sin(a)) * s;
    const std::size_t cell = nearest_in_component(g, comp, p, c.max_building_distance_m);
    if (anchors.empty() || anchors.back() != cell) anchors.push_back(cell);
  }
  // Places to visit join the loop in the order of their angle around the centre.
  if (!env.visit_points.empty()) {
    std::vector<std::pair<double, std::size_t>> ordered;
    const auto angle_of = [&](const Eigen::Vector2d& p) {
      const double a = std::atan2(p.y() - centre.y(), p.x() - centre.x()) - phase;
      return a - 2.0 * kPi * std::floor(a / (2.0 * kPi));
    };
    for (std::size_t cell : anchors)
      ordered.push_back({angle_of(g.centre(static_cast<int>(cell % g.nx), static_cast<int>(cell / g.nx))), cell});
    std::vector<std::size_t> visit_cells;
    for (const auto& p : env.visit_points) {
      visit_cells.push_back(nearest_in_component(g, comp, p));
      ordered.push_back({angle_of(p), visit_cells.back()});
    }
    std::stable_sort(ordered.begin(), ordered.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    anchors.clear();
    std::vector<std::size_t> visit_at;  // positions of visit points in the loop
    for (const auto& [a, cell] : ordered) {
      if (anchors.empty() || anchors.back() != cell) anchors.push_back(cell);
      if (std::find(visit_cells.begin(), visit_cells.end(), cell) != visit_cells.end() &&
          (visit_at.empty() || visit_at.back() != anchors.size() - 1))
        visit_at.push_back(anchors.size() - 1);
    }
    // Start at the visit point after the longest stretch without one, so the
    // visit points come first and together.
    if (env.start_at_visit_points && !visit_at.empty()) {
      const std::size_t n = anchors.size();
      std::size_t start = visit_at.front(), longest = 0;
      for (std::size_t k = 0; k < visit_at.size(); ++k) {
        const std::size_t prev = visit_at[(k + visit_at.size() - 1) % visit_at.size()];
        const std::size_t gap = (visit_at[k] + n - prev - 1) % n + 1;
        if (gap > longest) {
          longest = gap;
          start = visit_at[k];
        }
      }
      std::rotate(anchors.begin(), anchors.begin() + static_cast<std::ptrdiff_t>(start), anchors.end());
    }
  }
  if (!g.building_dist.empty())
    for (std::size_t cell : anchors) {
      const Eigen::Vector2d at = g.centre(static_cast<int>(cell % g.nx), static_cast<int>(cell / g.nx));
      spdlog::debug("{}: loop anchor at map ({:.0f}, {:.0f}), {:.1f} m from a building footprint", source, at.x(),
                    at.y(), g.building_dist[cell]);
    }
  if (anchors.size() < 2)
    throw InputError(source, InputError::field("flight.loop_radius_fraction"),
                     "the free space around the city centre is too small for a loop");

  // Each leg (anchor to anchor) is simplified on its own so the anchors stay
  // corners of the loop: simplifying the closed cell path as a whole collapses
  // it to its start point in open terrain, where every chord is free.
  std::vector<Eigen::Vector2d> loop;
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    const std::size_t a = anchors[k], b = anchors[(k + 1) % anchors.size()];
    const auto leg = astar(g, comp, a, b, 2.0 * r_req, c.street_centre_weight, c.max_building_distance_m,
                           c.far_from_buildings_weight);
    std::vector<Eigen::Vector2d> cells;
    cells.reserve(leg.size());
    for (const std::size_t i : leg) cells.push_back(g.centre(static_cast<int>(i % g.nx), static_cast<int>(i / g.nx)));
    const std::vector<Eigen::Vector2d> part = simplify(g, cells, r_req);
    for (std::size_t i = (k == 0 ? 0 : 1); i < part.size(); ++i) loop.push_back(part[i]);
  }
  // Drop near-duplicates; the loop is closed (last == first).
  std::vector<Eigen::Vector2d> clean;
  for (const auto& p : loop)
    if (clean.empty() || (p - clean.back()).norm() > 0.5) clean.push_back(p);
  if (clean.size() >= 2 && (clean.front() - clean.back()).norm() < 0.5) clean.pop_back();
  if (clean.size() < 2)
    throw InputError(source, InputError::field("flight.loop_anchors"), "planned loop degenerated to a point");

  double loop_len = 0.0;
  for (std::size_t i = 0; i < clean.size(); ++i) loop_len += (clean[(i + 1) % clean.size()] - clean[i]).norm();
  const double lap_time = loop_len / std::max(0.1, c.cruise_speed_mps) * 1.1;
  const std::size_t laps = static_cast<std::size_t>(std::ceil((c.duration_s + 30.0) / lap_time)) + 1;

  Route r;
  r.laps = laps;
  double t_est = 0.0, next_hover = c.hover_interval_s;
  Eigen::Vector2d prev = clean.front();
  for (std::size_t lap = 0; lap < laps; ++lap) {
    for (std::size_t i = 0; i < clean.size(); ++i) {
      const Eigen::Vector2d& p = clean[i];
      t_est += (p - prev).norm() / std::max(0.1, c.cruise_speed_mps);
      prev = p;
      double agl = c.height_agl_m + rng.uniform(-c.height_variation_m, c.height_variation_m) +
                   c.lap_height_step_m * static_cast<double>(lap);
      agl = std::clamp(agl, agl_min, L.max_height_agl_m);
      double hover = 0.0;
      if (c.hover_interval_s > 0.0 && t_est >= next_hover) {
        hover = c.hover_s;
        next_hover = t_est + c.hover_interval_s;
        t_est += hover;
      }
      r.points.emplace_back(p.x(), p.y(), agl);
      r.hover_s.push_back(hover);
      r.waypoint_index.push_back(-1);
    }
  }
  r.points.emplace_back(clean.front().x(), clean.front().y(), r.points.back().z());
  r.hover_s.push_back(0.0);
  r.waypoint_index.push_back(-1);
  // A random height per route point on a short leg would be a steep climb
  // that reverses at the next point (vertical acceleration and jerk beyond the
  // limits after smoothing): heights change by at most max_grade per metre.
  for (std::size_t i = 1; i < r.points.size(); ++i) {
    const double dz = c.max_grade * (r.points[i].head<2>() - r.points[i - 1].head<2>()).norm();
    r.points[i].z() = std::clamp(r.points[i].z(), r.points[i - 1].z() - dz, r.points[i - 1].z() + dz);
  }
  spdlog::debug("sim: auto route: loop of {} points, {:.0f} m, {} laps", clean.size(), loop_len, laps);
  return r;
}

Route waypoint_route(const FlightConfig& c, const FlightEnvironment& env, const std::string& source) {
  const WaypointList& w = c.waypoints;
  const std::size_t n = w.x_m.size();
  if (n < 2)
    throw InputError(source, InputError::field("flight.waypoints.x_m"),
                     "expected at least 2 waypoints for route: waypoints, got " + std::to_string(n));
  if (w.y_m.size() != n)
    throw InputError(source, InputError::field("flight.waypoints.y_m"),
                     "expected " + std::to_string(n) + " values (one per x_m), got " + std::to_string(w.y_m.size()));
  if (!w.height_agl_m.empty() && w.height_agl_m.size() != n)
    throw InputError(source, InputError::field("flight.waypoints.height_agl_m"),
                     "expected " + std::to_string(n) + " values (one per waypoint) or none, got " +
                         std::to_string(w.height_agl_m.size()));
  if (!w.hover_s.empty() && w.hover_s.size() != n)
    throw InputError(source, InputError::field("flight.waypoints.hover_s"),
                     "expected " + std::to_string(n) + " values (one per waypoint) or none, got " +
                         std::to_string(w.hover_s.size()));
  Route r;
  for (std::size_t i = 0; i < n; ++i) {
    const double agl = w.height_agl_m.empty() ? c.height_agl_m : w.height_agl_m[i];
    const std::string field = "flight.waypoints[" + std::to_string(i) + "]";
    if (!std::isfinite(w.x_m[i]) || !std::isfinite(w.y_m[i]))
      throw InputError(source, InputError::field(field), "expected finite x_m, y_m");
    if (!env.bounds.contains(Eigen::Vector2d(w.x_m[i], w.y_m[i])))
      throw InputError(source, InputError::field(field),
                       "waypoint " + std::to_string(i) + " at map (" + fmt(w.x_m[i]) + ", " + fmt(w.y_m[i]) +
                           ") lies outside the world [" + fmt(env.bounds.min().x()) + ", " +
                           fmt(env.bounds.max().x()) + "] x [" + fmt(env.bounds.min().y()) + ", " +
                           fmt(env.bounds.max().y()) + "]");
    if (agl < c.limits.min_height_agl_m || agl > c.limits.max_height_agl_m)
      throw InputError(source, InputError::field("flight.waypoints.height_agl_m[" + std::to_string(i) + "]"),
                       "expected a height above ground in [" + fmt(c.limits.min_height_agl_m) + ", " +
                           fmt(c.limits.max_height_agl_m) + "] m (flight.limits), got " + fmt(agl));
    const Eigen::Vector3d p(w.x_m[i], w.y_m[i], env.ground_z(w.x_m[i], w.y_m[i]) + agl);
    const double top = env.top_z(p.x(), p.y());
    const double d = env.clearance ? env.clearance(p, c.limits.min_clearance_m) : c.limits.min_clearance_m;
    if (top > p.z() || d < c.limits.min_clearance_m)
      throw InputError(source, InputError::field(field),
                       "waypoint " + std::to_string(i) + " at map " + fmt_xyz(p) +
                           (top > p.z() ? " is inside an obstacle (surface up to z = " + fmt(top) + ")"
                                        : " is " + fmt(d) + " m from an obstacle") +
                           "; needs flight.limits.min_clearance_m = " + fmt(c.limits.min_clearance_m) + " m");
    r.points.push_back({w.x_m[i], w.y_m[i], agl});
    r.hover_s.push_back(w.hover_s.empty() ? 0.0 : w.hover_s[i]);
    r.waypoint_index.push_back(static_cast<int>(i));
  }
  return r;
}

// ---------------------------------------------------------------------------
// Route -> dense path with fillets -> speed profile -> time law
// ---------------------------------------------------------------------------

struct PathSample {
  Eigen::Vector2d xy;
  double s = 0.0;        // arc length [m]
  double radius = kInf;  // curvature radius [m]
  double agl = 0.0;      // height above ground [m]
  double hold_s = 0.0;   // hover/turn time at this sample [s]
  bool stop = false;     // speed must be 0 here
  int route_point = -1;  // route point index this sample belongs to (after it)
};

std::vector<double> box_filter(const std::vector<double>& x, int half) {
  if (half <= 0 || x.empty()) return x;
  const int n = static_cast<int>(x.size());
  std::vector<double> prefix(n + 1, 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) {
    // Edges: average of the available window, symmetric shrink (keeps a start at rest at rest).
    const int h = std::min({half, i, n - 1 - i});
    y[i] = (prefix[i + h + 1] - prefix[i - h]) / (2 * h + 1);
  }
  return y;
}

std::vector<PathSample> dense_path(const Route& r, const FlightConfig& c) {
  const auto& P = r.points;
  const std::size_t n = P.size();
  std::vector<double> T(n, 0.0), R(n, 0.0);
  std::vector<int> turn_sign(n, 0);
  std::vector<double> phi(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d a = P[i].head<2>() - P[i - 1].head<2>();
    const Eigen::Vector2d b = P[i + 1].head<2>() - P[i].head<2>();
    const double la = a.norm(), lb = b.norm();
    if (la < 1e-6 || lb < 1e-6) continue;
    const double cross = a.x() * b.y() - a.y() * b.x();
    phi[i] = std::atan2(std::abs(cross), a.dot(b));  // turn angle
    turn_sign[i] = cross >= 0.0 ? 1 : -1;
    if (phi[i] < 1e-3 || r.hover_s[i] > 0.0) continue;
    // Fillet radius: at most corner_radius, leaving enough of both legs, and
    // cutting the corner by at most clearance_margin_m: e = r (1/cos(φ/2) − 1).
    double rad = c.corner_radius_m;
    const double cut = 1.0 / std::cos(0.5 * phi[i]) - 1.0;
    if (cut > 1e-9) rad = std::min(rad, c.clearance_margin_m / cut);
    const double tan_half = std::tan(0.5 * phi[i]);
    rad = std::min(rad, 0.45 * std::min(la, lb) / tan_half);
    if (rad < 0.05) continue;
    R[i] = rad;
    T[i] = rad * tan_half;
  }

  std::vector<PathSample> out;
  std::vector<double> vertex_s(n, 0.0);
  const auto emit = [&](const Eigen::Vector2d& xy, double radius, int rp) {
    PathSample s;
    s.xy = xy;
    s.radius = radius;
    s.route_point = rp;
    if (!out.empty()) s.s = out.back().s + (xy - out.back().xy).norm();
    out.push_back(s);
  };
  emit(P[0].head<2>(), kInf, 0);
  out.back().stop = true;
  vertex_s[0] = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d a = P[i].head<2>(), b = P[i + 1].head<2>();
    const double len = (b - a).norm();
    if (len < 1e-9) {
      vertex_s[i + 1] = out.back().s;
      out.back().hold_s += r.hover_s[i + 1];
      continue;
    }
    const Eigen::Vector2d u = (b - a) / len;
    const Eigen::Vector2d start = a + T[i] * u, end = b - T[i + 1] * u;
    const double seg = (end - start).norm();
    const int m = std::max(1, static_cast<int>(std::ceil(seg / kPathDs)));
    for (int k = 1; k <= m; ++k) emit(start + (end - start) * (static_cast<double>(k) / m), kInf, static_cast<int>(i));
    if (i + 1 == n - 1) {
      vertex_s[i + 1] = out.back().s;
      break;
    }
    if (T[i + 1] > 0.0) {
      // Arc around the fillet centre.
      const int sg = turn_sign[i + 1];
      const Eigen::Vector2d normal = sg * Eigen::Vector2d(-u.y(), u.x());
      const Eigen::Vector2d centre = end + R[i + 1] * normal;
      const Eigen::Vector2d r0 = end - centre;
      const double a0 = std::atan2(r0.y(), r0.x());
      const int m2 = std::max(2, static_cast<int>(std::ceil(R[i + 1] * phi[i + 1] / kPathDs)));
      for (int k = 1; k <= m2; ++k) {
        const double ang = a0 + sg * phi[i + 1] * (static_cast<double>(k) / m2);
        emit(centre + R[i + 1] * Eigen::Vector2d(std::cos(ang), std::sin(ang)), R[i + 1], static_cast<int>(i + 1));
        if (k == m2 / 2) vertex_s[i + 1] = out.back().s;
      }
    } else {
      vertex_s[i + 1] = out.back().s;
      out.back().route_point = static_cast<int>(i + 1);
      if (phi[i + 1] >= 1e-3 || r.hover_s[i + 1] > 0.0) {
        out.back().stop = true;
        // Turn on the spot: at least the time the yaw needs at its rate limit.
        const double turn = phi[i + 1] / (c.limits.max_yaw_rate_dps * kRadPerDeg) * 1.5;
        out.back().hold_s = std::max(r.hover_s[i + 1], turn);
      }
    }
  }
  out.back().stop = true;
  // Heights above ground: linear in arc length between route points.
  std::size_t seg = 0;
  for (auto& s : out) {
    while (seg + 2 < n && s.s > vertex_s[seg + 1]) ++seg;
    const double s0 = vertex_s[seg], s1 = vertex_s[seg + 1];
    const double f = s1 > s0 ? std::clamp((s.s - s0) / (s1 - s0), 0.0, 1.0) : 1.0;
    s.agl = (1.0 - f) * P[seg].z() + f * P[seg + 1].z();
  }
  // Auto routes: the piecewise-linear height profile smoothed along the path,
  // so the vertical speed changes gently at route points.
  if (c.route == RouteMode::kAuto && c.height_smoothing_m > 0.0) {
    std::vector<double> agl(out.size());
    for (std::size_t j = 0; j < out.size(); ++j) agl[j] = out[j].agl;
    const int h = static_cast<int>(std::round(0.25 * c.height_smoothing_m / kPathDs));
    agl = box_filter(box_filter(agl, h), h);
    for (std::size_t j = 0; j < out.size(); ++j) out[j].agl = agl[j];
  }
  return out;
}

struct TimeLaw {
  // Per dense-path sample: arrival time and speed; holds extend the time.
  std::vector<double> t_arrive, t_leave, v, a;  // a: constant acceleration on the piece to the next sample
};

TimeLaw time_law(const std::vector<PathSample>& path, const FlightConfig& c) {
  const std::size_t n = path.size();
  const double acc = c.limits.plan_accel_mps2;
  std::vector<double> vmax(n);
  const double cruise = std::min(c.cruise_speed_mps, c.limits.max_speed_mps);
  for (std::size_t j = 0; j < n; ++j) {
    double v = cruise;
    if (std::isfinite(path[j].radius)) v = std::min(v, std::sqrt(acc * path[j].radius));
    if (j + 1 < n) {
      const double ds = path[j + 1].s - path[j].s;
      if (ds > 1e-9) {
        const double slope = std::abs(path[j + 1].agl - path[j].agl) / ds;
        if (slope > 1e-9) v = std::min(v, c.limits.max_climb_mps / slope);
      }
    }
    if (path[j].stop) v = 0.0;
    vmax[j] = v;
  }
  TimeLaw L;
  L.v = vmax;
  for (std::size_t j = 1; j < n; ++j) {
    const double ds = path[j].s - path[j - 1].s;
    L.v[j] = std::min(L.v[j], std::sqrt(L.v[j - 1] * L.v[j - 1] + 2.0 * acc * ds));
  }
  for (std::size_t j = n - 1; j-- > 0;) {
    const double ds = path[j + 1].s - path[j].s;
    L.v[j] = std::min(L.v[j], std::sqrt(L.v[j + 1] * L.v[j + 1] + 2.0 * acc * ds));
  }
  L.t_arrive.resize(n);
  L.t_leave.resize(n);
  L.a.assign(n, 0.0);
  double t = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    if (j > 0) {
      const double ds = path[j].s - path[j - 1].s;
      const double vs = L.v[j - 1] + L.v[j];
      if (ds > 1e-12) {
        t += vs > 1e-12 ? 2.0 * ds / vs : 0.0;
        L.a[j - 1] = (L.v[j] * L.v[j] - L.v[j - 1] * L.v[j - 1]) / (2.0 * ds);
      }
    }
    L.t_arrive[j] = t;
    t += path[j].hold_s;
    L.t_leave[j] = t;
  }
  return L;
}

/// Arc length and index at time tau of the time law.
struct PathPoint {
  std::size_t j = 0;     // sample at or before
  double frac = 0.0;     // fraction to j+1
  bool holding = false;  // inside a hold of sample j
  double hold_frac = 0.0;
};

PathPoint locate(const std::vector<PathSample>& path, const TimeLaw& L, double tau) {
  PathPoint q;
  const std::size_t n = path.size();
  if (tau <= L.t_arrive[0]) return q;
  // Last j with t_arrive[j] <= tau.
  const auto it = std::upper_bound(L.t_arrive.begin(), L.t_arrive.end(), tau);
  std::size_t j = static_cast<std::size_t>(it - L.t_arrive.begin()) - 1;
  q.j = j;
  if (tau <= L.t_leave[j] || j + 1 >= n) {
    q.holding = path[j].hold_s > 0.0 && tau <= L.t_leave[j];
    q.hold_frac = q.holding ? (tau - L.t_arrive[j]) / path[j].hold_s : 0.0;
    return q;
  }
  const double dt = tau - L.t_leave[j];
  const double ds = path[j + 1].s - path[j].s;
  const double s = std::clamp(L.v[j] * dt + 0.5 * L.a[j] * dt * dt, 0.0, ds);  // constant acceleration piece
  q.frac = ds > 1e-12 ? s / ds : 0.0;
  return q;
}


}  // namespace

// ---------------------------------------------------------------------------
// Checks
// ---------------------------------------------------------------------------

TrajectoryCheck check_trajectory(const TrueTrajectory& truth, const FlightConfig& c, const FlightEnvironment& env) {
  TrajectoryCheck k;
  k.min_height_agl_m = kInf;
  k.max_height_agl_m = -kInf;
  k.min_clearance_m = 2.0 * c.limits.min_clearance_m;
  const double dt = kStep;
  Eigen::Vector3d last_checked(kInf, kInf, kInf), prev_p;
  Eigen::Vector3d prev_a = Eigen::Vector3d::Zero();
  double prev_yaw = 0.0;
  bool first = true;
  for (double t = truth.t_begin(); t <= truth.t_end() + 1e-9; t += dt) {
    const TrueState s = truth.state(t);
    k.max_speed_mps = std::max(k.max_speed_mps, s.v_map.norm());
    k.max_accel_mps2 = std::max(k.max_accel_mps2, s.a_map.norm());
    const Eigen::Matrix3d R = s.q_map_body.toRotationMatrix();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    if (!first) {
      k.max_jerk_mps3 = std::max(k.max_jerk_mps3, (s.a_map - prev_a).norm() / dt);
      k.max_yaw_rate_dps = std::max(k.max_yaw_rate_dps, std::abs(wrap_pi(yaw - prev_yaw)) / dt / kRadPerDeg);
      k.path_length_m += (s.p_map - prev_p).norm();
    }
    prev_a = s.a_map;
    prev_yaw = yaw;
    prev_p = s.p_map;
    first = false;
    if ((s.p_map - last_checked).norm() >= c.check_step_m) {
      last_checked = s.p_map;
      const double agl = s.p_map.z() - env.ground_z(s.p_map.x(), s.p_map.y());
      k.min_height_agl_m = std::min(k.min_height_agl_m, agl);
      k.max_height_agl_m = std::max(k.max_height_agl_m, agl);
      if (env.clearance) k.min_clearance_m = std::min(k.min_clearance_m, env.clearance(s.p_map, k.min_clearance_m));
    }
  }
  return k;
}

namespace {

/// A speed, acceleration, jerk or clearance limit broken by the smoothed flight
/// (an InputError like the others; auto routes retry slower, see below: the
/// smoothing window is a time, so a slower flight also cuts corners less).
struct DynamicsViolation : InputError {
  using InputError::InputError;
};

/// Finds the first violation of a limit and throws a precise InputError.
void enforce_limits(const TrueTrajectory& truth, const FlightConfig& c, const FlightEnvironment& env,
                    const Route& route, const std::vector<PathSample>& path, const TimeLaw& law, double pre,
                    const std::string& source) {
  const FlightLimits& L = c.limits;
  const auto where = [&](double t) {
    const PathPoint q = locate(path, law, t - truth.t_begin() + pre);
    const int rp = path[q.j].route_point;
    std::string w = "t = " + fmt(t) + " s";
    if (rp >= 0 && rp < static_cast<int>(route.waypoint_index.size()) && route.waypoint_index[rp] >= 0)
      w += ", after waypoint " + std::to_string(route.waypoint_index[rp]);
    else if (rp >= 0)
      w += ", after route point " + std::to_string(rp);
    return w;
  };
  Eigen::Vector3d last_checked(kInf, kInf, kInf);
  Eigen::Vector3d prev_a = Eigen::Vector3d::Zero();
  bool first = true;
  for (double t = truth.t_begin(); t <= truth.t_end() + 1e-9; t += kStep) {
    const TrueState s = truth.state(t);
    const std::string at = " at map " + fmt_xyz(s.p_map);
    if (s.v_map.norm() > L.max_speed_mps * 1.001)
      throw DynamicsViolation(source, where(t), "speed " + fmt(s.v_map.norm()) + " m/s" + at +
                                             " exceeds flight.limits.max_speed_mps = " + fmt(L.max_speed_mps));
    if (s.a_map.norm() > L.max_accel_mps2)
      throw DynamicsViolation(source, where(t), "acceleration " + fmt(s.a_map.norm()) + " m/s^2" + at +
                                             " exceeds flight.limits.max_accel_mps2 = " + fmt(L.max_accel_mps2));
    if (!first && (s.a_map - prev_a).norm() / kStep > L.max_jerk_mps3)
      throw DynamicsViolation(source, where(t), "jerk " + fmt((s.a_map - prev_a).norm() / kStep) + " m/s^3" + at +
                                             " exceeds flight.limits.max_jerk_mps3 = " + fmt(L.max_jerk_mps3));
    prev_a = s.a_map;
    first = false;
    if ((s.p_map - last_checked).norm() < c.check_step_m) continue;
    last_checked = s.p_map;
    const double agl = s.p_map.z() - env.ground_z(s.p_map.x(), s.p_map.y());
    if (agl < L.min_height_agl_m - 0.05 || agl > L.max_height_agl_m + 0.05)
      throw InputError(source, where(t), "height above ground " + fmt(agl) + " m" + at +
                                             " outside flight.limits [" + fmt(L.min_height_agl_m) + ", " +
                                             fmt(L.max_height_agl_m) + "] m");
    const double top = env.top_z(s.p_map.x(), s.p_map.y());
    if (top > s.p_map.z())
      throw InputError(source, where(t), "trajectory passes through an obstacle" + at + " (surface up to z = " +
                                             fmt(top) + ")");
    if (env.clearance) {
      const double d = env.clearance(s.p_map, L.min_clearance_m);
      if (d < L.min_clearance_m)
        throw DynamicsViolation(source, where(t), "trajectory passes " + fmt(d) + " m from an obstacle" + at +
                                               "; needs flight.limits.min_clearance_m = " +
                                               fmt(L.min_clearance_m) + " m");
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// generate_trajectory
// ---------------------------------------------------------------------------

namespace {

GeneratedTrajectory generate_once(const FlightConfig& c, const FlightEnvironment& env, std::uint64_t seed,
                                  const std::string& source) {
  if (!env.ground_z || !env.top_z)
    throw std::invalid_argument("generate_trajectory: environment needs ground_z and top_z");
  const FlightLimits& L = c.limits;
  if (L.min_height_agl_m > L.max_height_agl_m)
    throw InputError(source, InputError::field("flight.limits.min_height_agl_m"),
                     "expected min_height_agl_m <= max_height_agl_m");
  if (L.plan_accel_mps2 > L.max_accel_mps2)
    throw InputError(source, InputError::field("flight.limits.plan_accel_mps2"),
                     "expected plan_accel_mps2 <= max_accel_mps2");
  if (c.route == RouteMode::kAuto &&
      (c.height_agl_m < L.min_height_agl_m || c.height_agl_m > L.max_height_agl_m))
    throw InputError(source, InputError::field("flight.height_agl_m"),
                     "expected a height in the flight.limits band [" + fmt(L.min_height_agl_m) + ", " +
                         fmt(L.max_height_agl_m) + "] m, got " + fmt(c.height_agl_m));
  Rng rng(stream_seed(seed, "route"));

  GeneratedTrajectory out;
  out.route = c.route == RouteMode::kAuto ? plan_auto_route(c, env, rng, source) : waypoint_route(c, env, source);
  const std::vector<PathSample> path = dense_path(out.route, c);
  const TimeLaw law = time_law(path, c);

  const double window = c.smoothing_window_s > 0.0 ? c.smoothing_window_s : 4.0 * L.plan_accel_mps2 / L.max_jerk_mps3;
  const int half = static_cast<int>(std::round(0.5 * window / kStep));
  // Pre-roll: hold at the start so the spline's first knots and the filter see rest.
  const double pre = 2.0 * window + 4.0 * c.knot_dt_s + 1.0;
  const double path_end = law.t_leave.back();
  double duration = c.duration_s;
  if (c.route == RouteMode::kWaypoints) duration = std::min(duration, path_end + 1.0);
  if (path_end < duration && c.route == RouteMode::kAuto)
    throw InputError(source, InputError::field("flight.duration_s"),
                     "the planned laps last only " + fmt(path_end) + " s");
  const double tau_end = pre + duration + 2.0 * window + 4.0 * c.knot_dt_s + 1.0;
  const auto nsamp = static_cast<std::size_t>(std::ceil(tau_end / kStep)) + 1;

  // Ground under the path, smoothed along it (the UAV follows the terrain, not every kerb).
  std::vector<double> ground(path.size());
  for (std::size_t j = 0; j < path.size(); ++j) ground[j] = env.ground_z(path[j].xy.x(), path[j].xy.y());
  ground = box_filter(ground, static_cast<int>(std::round(5.0 / kPathDs)));

  // Heading along the path (unwrapped).
  std::vector<double> heading(path.size(), 0.0);
  for (std::size_t j = 0; j < path.size(); ++j) {
    const std::size_t a = j + 1 < path.size() ? j : j - 1;
    Eigen::Vector2d d = path[a + 1].xy - path[a].xy;
    double h = std::atan2(d.y(), d.x());
    if (j > 0) h = heading[j - 1] + wrap_pi(h - heading[j - 1]);
    heading[j] = h;
  }

  std::vector<double> px(nsamp), py(nsamp), pz(nsamp), yaw(nsamp);
  const double max_rate = L.max_yaw_rate_dps * kRadPerDeg;
  const double sweep = c.hover_yaw_sweep_deg * kRadPerDeg;
  const double pan = c.yaw_pan_deg * kRadPerDeg;
  for (std::size_t k = 0; k < nsamp; ++k) {
    const double tau_flight = std::max(0.0, static_cast<double>(k) * kStep - pre);
    const PathPoint q = locate(path, law, tau_flight);
    const std::size_t j = q.j, j1 = std::min(q.j + 1, path.size() - 1);
    const double f = q.frac;
    const Eigen::Vector2d xy = (1.0 - f) * path[j].xy + f * path[j1].xy;
    px[k] = xy.x();
    py[k] = xy.y();
    pz[k] = (1.0 - f) * (ground[j] + path[j].agl) + f * (ground[j1] + path[j1].agl);
    double target;
    if (q.holding) {
      const double in = j > 0 ? heading[j - 1] : heading[j];
      target = in + (heading[j] - in) * smoothstep(q.hold_frac) + sweep * std::sin(kPi * q.hold_frac);
    } else {
      target = (1.0 - f) * heading[j] + f * heading[j1];
    }
    // Pan while moving, faded in and out with the speed.
    const double v = (1.0 - f) * law.v[j] + f * law.v[j1];
    const double fade = std::clamp(v / std::max(0.1, c.cruise_speed_mps), 0.0, 1.0);
    target += fade * pan * std::sin(2.0 * kPi * tau_flight / c.yaw_pan_period_s);
    if (k == 0) {
      yaw[k] = target;
    } else {
      yaw[k] = yaw[k - 1] + std::clamp(target - yaw[k - 1], -max_rate * kStep, max_rate * kStep);
    }
  }
  px = box_filter(box_filter(px, half), half);
  py = box_filter(box_filter(py, half), half);
  pz = box_filter(box_filter(pz, half), half);
  yaw = box_filter(box_filter(yaw, half), half);

  // Position spline first (knots = the smoothed samples at the knot times),
  // then the multirotor attitude from its acceleration: thrust axis z_b along
  // a − g, heading from the yaw.
  const double kdt = c.knot_dt_s;
  const std::size_t nknots = static_cast<std::size_t>(std::ceil(duration / kdt)) + 3;
  const auto at = [&](const std::vector<double>& x, double tau) {
    const double u = tau / kStep;
    const std::size_t i = std::min(static_cast<std::size_t>(std::max(0.0, std::floor(u))), x.size() - 2);
    const double f = std::clamp(u - static_cast<double>(i), 0.0, 1.0);
    return (1.0 - f) * x[i] + f * x[i + 1];
  };
  std::vector<geometry::SE3d> knots(nknots);
  for (std::size_t kk = 0; kk < nknots; ++kk) {
    const double tau = pre + (static_cast<double>(kk) - 1.0) * kdt;
    knots[kk] = geometry::SE3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(at(px, tau), at(py, tau), at(pz, tau)));
  }
  geometry::CubicBSpline pos_spline(c.start_time_s, kdt, knots);
  const Eigen::Vector3d g_up(0.0, 0.0, 9.80665);
  Eigen::Quaterniond prev_q = Eigen::Quaterniond::Identity();
  for (std::size_t kk = 0; kk < nknots; ++kk) {
    const double t = std::clamp(c.start_time_s + (static_cast<double>(kk) - 1.0) * kdt, pos_spline.t_min(),
                                pos_spline.t_max());
    const Eigen::Vector3d thrust = pos_spline.linear_acceleration_world(t) + g_up;
    const Eigen::Vector3d zb = thrust.normalized();
    const double psi = at(yaw, pre + (static_cast<double>(kk) - 1.0) * kdt);
    const Eigen::Vector3d xc(std::cos(psi), std::sin(psi), 0.0);
    const Eigen::Vector3d yb = zb.cross(xc).normalized();
    const Eigen::Vector3d xb = yb.cross(zb);
    Eigen::Matrix3d R;
    R << xb, yb, zb;
    Eigen::Quaterniond q(R);
    q.normalize();
    if (kk > 0 && q.dot(prev_q) < 0.0) q.coeffs() = -q.coeffs();
    prev_q = q;
    knots[kk] = geometry::SE3d(q, knots[kk].t);
  }
  out.truth = TrueTrajectory(geometry::CubicBSpline(c.start_time_s, kdt, knots));

  enforce_limits(out.truth, c, env, out.route, path, law, pre, source);
  out.check = check_trajectory(out.truth, c, env);
  return out;
}

}  // namespace

GeneratedTrajectory generate_trajectory(const FlightConfig& c, const FlightEnvironment& env, std::uint64_t seed,
                                        const std::string& source) {
  // An auto route is planned with plan_accel_mps2 and cruise_speed_mps, but the
  // terrain following and height changes add vertical acceleration after the
  // smoothing, and the smoothing cuts corners towards obstacles: when the result
  // breaks a dynamics or clearance limit, the same route is flown slower (speed
  // and planned acceleration x retry_slowdown), a few times.
  FlightConfig cur = c;
  for (int attempt = 0;; ++attempt) {
    try {
      return generate_once(cur, env, seed, source);
    } catch (const DynamicsViolation& e) {
      if (c.route != RouteMode::kAuto || attempt >= c.limits.retries) throw;
      spdlog::info("{}; flying the auto route slower", e.what());
      cur.cruise_speed_mps *= c.limits.retry_slowdown;
      cur.limits.plan_accel_mps2 *= c.limits.retry_slowdown;
    }
  }
}

}  // namespace georeg::sim
