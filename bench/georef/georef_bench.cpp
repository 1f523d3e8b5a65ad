// Georef timing (issue 6): one local map's grid search (registration of every
// hypothesis, merging, s_W of the distinct ones, slippage) for R = 8 m / s = 4 m
// (the paper's timed setting), R = 8 m / s = 2 m and R = 16 m / s = 2 m, and one
// plausibility score s_W.
//
// The local map is sized like a real one of the campus flight (local_maps.csv
// of /tmp/s3_out_campus: 26 scans, 1.7-2.3 M points after the local map's
// 0.1 m voxel filter, ~1.2 k / 4 k / 13 k surfels at 4 / 2 / 1 m): 26 scans
// 0.6 m apart along a street of a 160 m x 160 m block city (a 5 x 5 grid of
// buildings 8-20 m high, 14 m streets), each a 128 x 1024 beam scan over
// -45..+45 deg elevation to 75 m, exact ray casting, 0.1 m voxel filter per
// scan; surfels at the model's levels (4, 2, 1 m); s_W on
// georef::scoring_points of every scan. GNSS 5 m off.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>

#include "georef/synthetic_scene.h"
#include "georeg/common/log.h"
#include "georeg/georef/grid_search.h"

using namespace georeg;
using Eigen::Vector3d;

namespace {

constexpr double kBenchLocalVoxelM = 0.1;  // odometry::LocalMapConfig::points_voxel_m

struct LocalMapFixture {
  surfel::SurfelMapConfig levels = [] {
    surfel::SurfelMapConfig c;
    c.cell_sizes_m = {4.0, 2.0, 1.0};  // model::ModelBuildConfig's surfel levels
    return c;
  }();
  surfel::SurfelMap model{levels};
  surfel::SurfelMap local{levels};
  model::HeightMap hmap;
  georef::LocalMapInput input;
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();
  std::size_t local_points = 0, scored_points = 0;
};

const LocalMapFixture& fixture() {
  static const LocalMapFixture f = [] {
    LocalMapFixture f;
    test::Scene s;
    s.half_extent = 80.0;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> height(8.0, 20.0), jitter(-2.0, 2.0);
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) {
        const double x0 = -75.0 + 31.0 * i + jitter(rng), y0 = -75.0 + 31.0 * j + jitter(rng);
        s.boxes.push_back({x0, x0 + 17.0 + jitter(rng), y0, y0 + 15.0 + jitter(rng), height(rng)});
      }
    }
    for (const auto& p : s.samples(0.15)) f.model.add(p);
    f.model.finalize();
    f.hmap = test::rasterize(s);
    f.T_true.linear() = Eigen::AngleAxisd(0.35, Vector3d::UnitZ()).toRotationMatrix();
    f.T_true.translation() = Vector3d(3.0, -2.0, 0.5);
    const Eigen::Isometry3d T_local_map = f.T_true.inverse();
    for (int k = 0; k < 26; ++k) {
      // Along the street between the second and third row of buildings.
      const Vector3d o_map(-7.5 + 0.6 * k, -21.0 + 0.05 * k, 8.0);
      georef::ScanRays scan;
      scan.origin = T_local_map * o_map;
      std::vector<Eigen::Vector3f> pts;
      for (const auto& p : test::cast_scan_exact(s, o_map, 128, 1024, -45.0, 45.0, 75.0, rng))
        pts.push_back((T_local_map * p).cast<float>());
      pts = georef::voxel_filter(pts, kBenchLocalVoxelM);
      f.local.add(pts, Eigen::Isometry3d::Identity());
      f.local_points += pts.size();
      scan.points = georef::scoring_points(pts, georef::PlausibilityConfig{});
      f.scored_points += scan.points.size();
      f.input.scans.push_back(std::move(scan));
    }
    f.local.finalize();
    f.input.surfels = &f.local;
    f.input.center_local = T_local_map * Vector3d(0, -20.5, 8);
    f.input.T_map_local_init = georef::apply_offset(f.T_true, f.input.center_local, Vector3d(4.0, -3.0, 0.0));
    return f;
  }();
  return f;
}

void add_fixture_counters(benchmark::State& state, const LocalMapFixture& f) {
  state.counters["local_points"] = double(f.local_points);
  for (std::size_t l = 0; l < f.local.num_levels(); ++l)
    state.counters["surfels_" + std::to_string(int(f.local.cell_size(l) * 10)) + "dm"] =
        double(f.local.surfels(l).size());
}

void BM_GridSearch(benchmark::State& state) {
  if (const char* level = std::getenv("GEOREG_LOG")) georeg::set_log_level(level);  // debug: time per stage
  const LocalMapFixture& f = fixture();
  georef::GridSearchConfig grid;
  grid.radius_m = double(state.range(0));
  grid.step_m = double(state.range(1));
  std::size_t hyps = 0, unique = 0, accepted = 0;
  double err = 0.0;
  for (auto _ : state) {
    const auto r = georef::refine_local_map(f.model, f.hmap, f.input, grid, {}, {});
    hyps = r.n_hypotheses;
    unique = r.n_unique;
    accepted += r.accepted;
    err = (r.T_ref * f.input.center_local - f.T_true * f.input.center_local).norm();
    benchmark::DoNotOptimize(r.T_ref);
  }
  state.counters["hypotheses"] = double(hyps);
  state.counters["unique"] = double(unique);
  state.counters["accepted"] = double(accepted) / double(state.iterations());
  state.counters["error_m"] = err;
  add_fixture_counters(state, f);
}
BENCHMARK(BM_GridSearch)->Args({8, 4})->Args({8, 2})->Args({16, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg 1: with the height-map blocks the pipeline shares across local maps
// (georef::RefineSetup), as the grid search scores; arg 0: the plain traversal.
void BM_PlausibilityScore(benchmark::State& state) {
  const LocalMapFixture& f = fixture();
  const georef::HeightMapBlocks blocks = georef::height_map_blocks(f.hmap);
  const georef::HeightMapBlocks* b = state.range(0) != 0 ? &blocks : nullptr;
  std::size_t points = 0;
  for (auto _ : state) {
    const auto r = georef::plausibility_score(f.hmap, f.input.scans, f.T_true, {}, b);
    points = r.points;
    benchmark::DoNotOptimize(r.s_W);
  }
  state.counters["points"] = double(points);
  add_fixture_counters(state, f);
}
BENCHMARK(BM_PlausibilityScore)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
