// The canyon preset's auto route for seeds 1..10, fast: the preset's city
// (generate_city with the simulator's stream) as building prisms on flat
// ground, a raster lookup instead of the world and its ray caster. Every
// route is planned and flown within the limits, keeps min_clearance_m from
// every building, and passes through the canyon streets. (The same seeds
// through the true world, with balconies, lamps and trees:
// bench/sim/seed_sweep.sh, docs/simulator.md.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "georeg/sim/city_generator.h"
#include "georeg/sim/gauss_markov.h"
#include "georeg/sim/scenario.h"
#include "georeg/sim/trajectory_generator.h"

namespace georeg::sim {
namespace {

/// Buildings as prisms (footprint x [0, top - ground]) on flat ground z = 0, map frame.
struct FlatCity {
  double cell = 0.25;
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  int nx = 0, ny = 0;
  std::vector<float> top;  // building height per cell, 0 = open
  Eigen::AlignedBox2d bounds;
  std::vector<Eigen::Vector2d> visit;

  explicit FlatCity(const City& city) {
    const Eigen::Vector2d o = city.origin.head<2>();
    bounds = Eigen::AlignedBox2d(city.bounds.min() - o, city.bounds.max() - o);
    lo = bounds.min();
    nx = static_cast<int>(std::ceil(bounds.sizes().x() / cell));
    ny = static_cast<int>(std::ceil(bounds.sizes().y() / cell));
    top.assign(static_cast<std::size_t>(nx) * ny, 0.0f);
    for (const BuildingInfo& b : city.buildings) {
      Eigen::AlignedBox2d box;
      for (const auto& p : b.footprint[0]) box.extend(p - o);
      for (int iy = std::max(0, cy(box.min().y())); iy <= std::min(ny - 1, cy(box.max().y())); ++iy)
        for (int ix = std::max(0, cx(box.min().x())); ix <= std::min(nx - 1, cx(box.max().x())); ++ix) {
          const Eigen::Vector2d c = lo + Eigen::Vector2d(ix + 0.5, iy + 0.5) * cell + o;
          bool in = false;  // even-odd over all rings (courtyards are holes)
          for (const auto& ring : b.footprint)
            for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
              if ((ring[i].y() > c.y()) != (ring[j].y() > c.y()) &&
                  c.x() < ring[j].x() + (ring[i].x() - ring[j].x()) * (c.y() - ring[j].y()) / (ring[i].y() - ring[j].y()))
                in = !in;
          if (in) at(ix, iy) = std::max(at(ix, iy), static_cast<float>(b.top_z - b.ground_z));
        }
    }
    for (const Street& st : city.streets)
      if (st.canyon)
        for (double f : {0.3, 0.7}) visit.push_back((1.0 - f) * st.a + f * st.b - o);
  }
  int cx(double x) const { return static_cast<int>(std::floor((x - lo.x()) / cell)); }
  int cy(double y) const { return static_cast<int>(std::floor((y - lo.y()) / cell)); }
  float& at(int ix, int iy) { return top[static_cast<std::size_t>(iy) * nx + ix]; }
  float at(int ix, int iy) const { return top[static_cast<std::size_t>(iy) * nx + ix]; }
  double top_z(double x, double y) const {
    const int ix = cx(x), iy = cy(y);
    return ix >= 0 && iy >= 0 && ix < nx && iy < ny ? at(ix, iy) : 0.0;
  }
  double clearance(const Eigen::Vector3d& p, double r) const {
    double d = std::min(r, std::max(0.0, p.z()));
    for (int iy = std::max(0, cy(p.y() - r)); iy <= std::min(ny - 1, cy(p.y() + r)); ++iy)
      for (int ix = std::max(0, cx(p.x() - r)); ix <= std::min(nx - 1, cx(p.x() + r)); ++ix) {
        if (at(ix, iy) <= 0.0f) continue;
        const Eigen::Vector3d a(lo.x() + ix * cell, lo.y() + iy * cell, 0.0);
        const Eigen::AlignedBox3d box(a, a + Eigen::Vector3d(cell, cell, at(ix, iy)));
        d = std::min(d, std::sqrt(box.squaredExteriorDistance(p)));
      }
    return d;
  }
  FlightEnvironment environment() const {
    FlightEnvironment env;
    env.bounds = bounds;
    env.ground_z = [](double, double) { return 0.0; };
    env.top_z = [this](double x, double y) { return top_z(x, y); };
    env.clearance = [this](const Eigen::Vector3d& p, double r) { return clearance(p, r); };
    env.visit_points = visit;
    return env;
  }
};

TEST(CanyonRoute, SeedsOneToTenKeepClearAndPassTheCanyons) {
  const ScenarioConfig s = scenario_preset("canyon");
  const FlightLimits& L = s.flight.limits;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const FlatCity city(generate_city(s.city, stream_seed(seed, "city")));  // simulate()'s city stream
    ASSERT_FALSE(city.visit.empty());
    const FlightEnvironment env = city.environment();
    GeneratedTrajectory g;
    ASSERT_NO_THROW(g = generate_trajectory(s.flight, env, stream_seed(seed, "flight"), "scenario canyon"));
    EXPECT_GE(g.check.min_clearance_m, L.min_clearance_m);
    EXPECT_LE(g.check.max_accel_mps2, L.max_accel_mps2);
    EXPECT_LE(g.check.max_jerk_mps3, L.max_jerk_mps3);
    EXPECT_NEAR(g.truth.duration(), s.flight.duration_s, s.flight.knot_dt_s + 1e-9);
    // Independent of the generator's own check: the start (where seed 3 once
    // failed) and every 0.5 m along the flight.
    Eigen::Vector3d last(1e9, 1e9, 1e9);
    for (double t = g.truth.t_begin(); t <= g.truth.t_end(); t += 0.1) {
      const Eigen::Vector3d p = g.truth.state(t).p_map;
      if ((p - last).norm() < 0.5 && t > g.truth.t_begin()) continue;
      last = p;
      ASSERT_GE(city.clearance(p, 2.0 * L.min_clearance_m), L.min_clearance_m) << "t = " << t;
    }
    // The route passes the canyon streets (their visit points were reachable).
    for (const Eigen::Vector2d& v : city.visit) {
      double d = std::numeric_limits<double>::infinity();
      for (const auto& p : g.route.points) d = std::min(d, (p.head<2>() - v).norm());
      EXPECT_LT(d, 2.0) << "canyon visit point (" << v.transpose() << ")";
    }
  }
}

}  // namespace
}  // namespace georeg::sim
