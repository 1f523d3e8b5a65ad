// Rays per second of simulate_scan on the default synthetic campus (400 m x 400 m),
// and the time to build the true world. Target (issue 4): a 166 s flight at
// 1024x10 (~2.2e8 rays) in <= 60 s end to end, i.e. >= ~4e6 rays/s with point output.
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <memory>
#include <numbers>

#include "georeg/sim/lidar_model.h"
#include "georeg/sim/raycaster.h"
#include "georeg/sim/world.h"

namespace {

using namespace georeg::sim;

struct Scene {
  City city;
  World world;
  std::unique_ptr<RayCaster> caster;
  OusterBeams beams;
};

Scene& scene() {
  static Scene* s = [] {
    auto* sc = new Scene;
    sc->city = generate_city(CityConfig{}, 1);
    sc->world = build_world(sc->city, WorldConfig{}, 1);
    sc->caster = std::make_unique<RayCaster>(sc->world);
    sc->beams = load_ouster_metadata(std::string(GEOREG_SHARED_DATA_DIR) + "/lidar/OS-0-128-U1_v2.3.0_1024x10.json");
    return sc;
  }();
  return *s;
}

/// A UAV flying a circle of 60 m radius at 35 m above ground, 6 m/s.
Eigen::Isometry3d flight(const Scene& s, double t) {
  const Eigen::Vector2d c = s.city.bounds.center() - s.city.origin.head<2>();
  const double w = 6.0 / 60.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(c.x() + 60.0 * std::cos(w * t), c.y() + 60.0 * std::sin(w * t),
                                    s.caster->ground_height(c.x(), c.y()) + 35.0);
  T.linear() = (Eigen::AngleAxisd(w * t + 0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  return T;
}

void BM_SimulateScan(benchmark::State& state) {
  Scene& s = scene();
  LidarConfig cfg;
  cfg.columns = static_cast<int>(state.range(0));
  double stamp = 0.0;
  std::size_t rays = 0, points = 0;
  // Process CPU time of all threads: on a shared, overloaded machine wall time
  // says little; rays per CPU-second x cores is the rate on an idle machine.
  const std::clock_t cpu0 = std::clock();
  for (auto _ : state) {
    s.caster->set_time(stamp + 0.05);
    ScanStats st;
    auto cloud = simulate_scan(*s.caster, s.beams, cfg, stamp, [&](double t) { return flight(s, t); },
                               static_cast<std::uint64_t>(stamp * 10), &st);
    benchmark::DoNotOptimize(cloud.xyz.data());
    rays += st.rays;
    points += st.returns;
    stamp += 0.1;
  }
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
  state.counters["points_per_scan"] = static_cast<double>(points) / static_cast<double>(state.iterations());
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  state.counters["rays_per_cpu_s"] = static_cast<double>(rays) / cpu_s;
}
BENCHMARK(BM_SimulateScan)->Arg(1024)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_BuildWorld(benchmark::State& state) {
  const City city = generate_city(CityConfig{}, 2);
  for (auto _ : state) {
    World w = build_world(city, WorldConfig{}, 2);
    RayCaster rc(w);
    benchmark::DoNotOptimize(&rc);
    state.counters["triangles"] = static_cast<double>(w.mesh.size());
  }
}
BENCHMARK(BM_BuildWorld)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
