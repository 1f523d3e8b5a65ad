// Georef timing (issue 6): one local map's grid search (registration of every
// hypothesis, merging, s_W of the distinct ones, slippage) for R = 8 m / s = 4 m
// (the paper's timed setting), R = 8 m / s = 2 m and R = 16 m / s = 2 m, and one
// plausibility score s_W. The local map: 11 scans along a 15 m path through a
// synthetic block of buildings (tests/georef/synthetic_scene.h), GNSS 5 m off.
#include <benchmark/benchmark.h>

#include <random>

#include "georef/synthetic_scene.h"
#include "georeg/georef/grid_search.h"

using namespace georeg;
using Eigen::Vector3d;

namespace {

struct LocalMapFixture {
  surfel::SurfelMap model{surfel::SurfelMapConfig{}};
  surfel::SurfelMap local{surfel::SurfelMapConfig{}};
  model::HeightMap hmap;
  georef::LocalMapInput input;
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();
};

const LocalMapFixture& fixture() {
  static const LocalMapFixture f = [] {
    LocalMapFixture f;
    test::Scene s;
    s.boxes = {{8, 16, -10, 4, 10},  {-18, -9, 5, 15, 14}, {-6, 2, -20, -12, 7}, {20, 30, 10, 22, 12},
               {-32, -22, -18, -6, 9}, {-4, 6, 14, 24, 16}, {24, 34, -26, -14, 8}};
    for (const auto& p : s.samples(0.15)) f.model.add(p);
    f.model.finalize();
    f.hmap = test::rasterize(s);
    f.T_true.linear() = Eigen::AngleAxisd(0.35, Vector3d::UnitZ()).toRotationMatrix();
    f.T_true.translation() = Vector3d(3.0, -2.0, 0.5);
    const Eigen::Isometry3d T_local_map = f.T_true.inverse();
    std::mt19937 rng(1);
    for (int k = 0; k <= 10; ++k) {
      const Vector3d o_map(-7.5 + 1.5 * k, -3.0 + 0.2 * k, 6.0);
      georef::ScanRays scan;
      scan.origin = T_local_map * o_map;
      std::vector<Eigen::Vector3f> pts;
      for (const auto& p : test::cast_scan(s, o_map, rng)) pts.push_back((T_local_map * p).cast<float>());
      for (const auto& p : pts) f.local.add(p.cast<double>());
      scan.points = georef::voxel_filter(pts, georef::PlausibilityConfig{}.voxel_m);
      f.input.scans.push_back(std::move(scan));
    }
    f.local.finalize();
    f.input.surfels = &f.local;
    f.input.center_local = T_local_map * Vector3d(0, -2, 6);
    f.input.T_map_local_init = georef::apply_offset(f.T_true, f.input.center_local, Vector3d(4.0, -3.0, 0.0));
    return f;
  }();
  return f;
}

void BM_GridSearch(benchmark::State& state) {
  const LocalMapFixture& f = fixture();
  georef::GridSearchConfig grid;
  grid.radius_m = double(state.range(0));
  grid.step_m = double(state.range(1));
  std::size_t hyps = 0, unique = 0, accepted = 0;
  for (auto _ : state) {
    const auto r = georef::refine_local_map(f.model, f.hmap, f.input, grid, {}, {});
    hyps = r.n_hypotheses;
    unique = r.n_unique;
    accepted += r.accepted;
    benchmark::DoNotOptimize(r.T_ref);
  }
  state.counters["hypotheses"] = double(hyps);
  state.counters["unique"] = double(unique);
  state.counters["accepted"] = double(accepted) / double(state.iterations());
}
BENCHMARK(BM_GridSearch)->Args({8, 4})->Args({8, 2})->Args({16, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlausibilityScore(benchmark::State& state) {
  const LocalMapFixture& f = fixture();
  std::size_t points = 0;
  for (auto _ : state) {
    const auto r = georef::plausibility_score(f.hmap, f.input.scans, f.T_true, {});
    points = r.points;
    benchmark::DoNotOptimize(r.s_W);
  }
  state.counters["points"] = double(points);
}
BENCHMARK(BM_PlausibilityScore)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
