// Surfel module benchmarks: map build rate, serialisation, and one
// registration of a local-map-sized scene (~1e5 points of a few buildings,
// as a UAV sees in 10 s) against a model-sized surfel map, for soft / hard
// association and 27 / 8-cell neighbourhoods, on 1 and 2 threads.
//
// Counters: iterations (LM iterations over all levels), err_mm / err_deg
// (distance to the true pose), assoc (finest-level associations).
// BM_Basin: fraction of random initial offsets of a given size that converge
// to within 5 cm / 0.2° (grid-search radius question, [P] III-C).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <random>
#include <sstream>
#include <vector>

#include "georeg/surfel/registration.h"
#include "surfel/synthetic_scene.h"

namespace georeg::surfel {
namespace {

using testing::Rect;

// A model tile: half_m × half_m around the origin, a grid of buildings
// (boxes and gables with random size / yaw / height), ground plane.
std::vector<Rect> city(double half_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Rect> r = {{Eigen::Vector3d(-half_m, -half_m, 0), Eigen::Vector3d(2 * half_m, 0, 0),
                          Eigen::Vector3d(0, 2 * half_m, 0)}};
  const double block = 30.0;
  for (double x = -half_m + 5; x + 20 < half_m; x += block)
    for (double y = -half_m + 5; y + 20 < half_m; y += block) {
      const double w = 8 + 10 * U(rng), d = 8 + 10 * U(rng), h = 5 + 15 * U(rng);
      const double yaw = 0.6 * (U(rng) - 0.5);
      const auto b = U(rng) < 0.5 ? testing::box_building({x, y, 0}, w, d, h, yaw)
                                  : testing::gable_building({x, y, 0}, w, d, h, 2 + 3 * U(rng), yaw);
      r.insert(r.end(), b.begin(), b.end());
    }
  return r;
}

// The part of a model tile a UAV sees in 10 s: rectangles clipped to a box.
std::vector<Rect> visible(const std::vector<Rect>& all, double half_m) {
  std::vector<Rect> out;
  for (const Rect& r : all) {
    const Eigen::Vector3d c = r.origin + 0.5 * (r.u + r.v);
    if (std::abs(c.x()) < half_m && std::abs(c.y()) < half_m) out.push_back(r);
  }
  // Ground of the seen area only.
  out.front() = {Eigen::Vector3d(-half_m, -half_m, 0), Eigen::Vector3d(2 * half_m, 0, 0),
                 Eigen::Vector3d(0, 2 * half_m, 0)};
  return out;
}

struct World {
  SurfelMap model;
  std::vector<Eigen::Vector3d> scene_pts_world;
  std::size_t model_points = 0;
};

const World& world() {
  static const World w = [] {
    World out;
    const auto tile = city(150.0, 11);  // 300 m × 300 m
    const auto pts = testing::sample(tile, 10.0, 0.0, 1);  // 10 pts/m² ≈ 0.1 m² per point ([P] III-A)
    out.model_points = pts.size();
    out.model.add(pts, Eigen::Isometry3d::Identity());
    out.model.finalize();
    // ~1e5 points: a 60 m × 60 m local map with a few buildings, noise 2 cm.
    const auto seen = visible(tile, 30.0);
    double area = 0;
    for (const auto& r : seen) area += r.area();
    out.scene_pts_world = testing::sample(seen, 1.0e5 / area, 0.02, 2);
    return out;
  }();
  return w;
}

SurfelMap scene_map(const Eigen::Isometry3d& T_true) {
  SurfelMap s;
  s.add(world().scene_pts_world, T_true.inverse());
  s.finalize();
  return s;
}

void BM_Register(benchmark::State& state) {
  const bool hard = state.range(0) != 0;
  const bool nb8 = state.range(1) != 0;
  const int threads = static_cast<int>(state.range(2));
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const auto T_true = testing::make_pose({0.4, -0.3, 0.15}, 0.5, -0.5, 2.0);
  const World& w = world();
  const SurfelMap scene = scene_map(T_true);
  RegistrationConfig cfg;
  cfg.association.type = hard ? AssociationType::kHard : AssociationType::kSoft;
  cfg.association.neighbourhood = nb8 ? Neighbourhood::kCells8 : Neighbourhood::kCells27;
  RegistrationResult r;
  for (auto _ : state) {
    r = register_surfels(w.model, scene, Eigen::Isometry3d::Identity(), cfg);
    benchmark::DoNotOptimize(r.T_model_scene);
  }
  state.counters["iterations"] = r.iterations;
  state.counters["err_mm"] = 1e3 * (r.T_model_scene.translation() - T_true.translation()).norm();
  state.counters["err_deg"] = testing::rotation_error_deg(r.T_model_scene, T_true);
  state.counters["assoc"] = static_cast<double>(r.num_associations);
  state.counters["threads"] = threads;
  std::size_t ns = 0;
  for (std::size_t l = 0; l < scene.num_levels(); ++l) ns += scene.surfels(l).size();
  state.counters["scene_surfels"] = static_cast<double>(ns);
  state.counters["scene_points"] = static_cast<double>(w.scene_pts_world.size());
  state.SetLabel(std::string(hard ? "hard" : "soft") + (nb8 ? "/cells8" : "/cells27"));
}
BENCHMARK(BM_Register)
    ->ArgNames({"hard", "cells8", "threads"})
    ->ArgsProduct({{0, 1}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Build rate of a surfel map (4 levels) from a float cloud, points/s.
void BM_BuildMap(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const auto pts = testing::to_float(testing::sample(city(60.0, 3), 10.0, 0.01, 4));
  std::size_t bytes = 0;
  for (auto _ : state) {
    SurfelMap m;
    m.add(pts, Eigen::Isometry3d::Identity());
    m.finalize();
    bytes = m.memory_bytes();
    benchmark::DoNotOptimize(m.surfels(0).data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pts.size()));
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["bytes_per_point"] = static_cast<double>(bytes) / static_cast<double>(pts.size());
}
BENCHMARK(BM_BuildMap)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Streaming add(p) one point at a time (the model builder's sampling stream).
void BM_BuildMapStreaming(benchmark::State& state) {
  const auto pts = testing::sample(city(60.0, 3), 10.0, 0.01, 4);
  for (auto _ : state) {
    SurfelMap m;
    for (const auto& p : pts) m.add(p);
    m.finalize();
    benchmark::DoNotOptimize(m.surfels(0).data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pts.size()));
}
BENCHMARK(BM_BuildMapStreaming)->Unit(benchmark::kMillisecond)->UseRealTime();

// A 1 km² tile at model density: ~1e7 points streamed in; memory of the map.
void BM_BuildTile1km2(benchmark::State& state) {
  const auto tile = city(500.0, 5);
  std::size_t bytes = 0, n = 0;
  for (auto _ : state) {
    std::mt19937 rng(6);
    SurfelMap m;
    std::vector<Eigen::Vector3d> buf;
    n = 0;
    for (const Rect& r : tile) {  // stream rectangle by rectangle, never hold the tile
      buf.clear();
      testing::sample_rect(r, 10.0, 0.0, rng, buf);
      for (const auto& p : buf) m.add(p);
      n += buf.size();
    }
    m.finalize();
    bytes = m.memory_bytes();
    benchmark::DoNotOptimize(m.surfels(0).data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["points"] = static_cast<double>(n);
  state.counters["map_MiB"] = static_cast<double>(bytes) / (1024.0 * 1024.0);
}
BENCHMARK(BM_BuildTile1km2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_Serialize(benchmark::State& state) {
  const SurfelMap& m = world().model;
  std::size_t n = 0;
  for (auto _ : state) {
    std::stringstream ss;
    m.serialize(ss);
    n = ss.str().size();
    benchmark::DoNotOptimize(n);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_Serialize)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Deserialize(benchmark::State& state) {
  std::stringstream src;
  world().model.serialize(src);
  const std::string bytes = src.str();
  for (auto _ : state) {
    std::istringstream in(bytes);
    const SurfelMap m = SurfelMap::deserialize(in);
    benchmark::DoNotOptimize(m.num_points());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_Deserialize)->Unit(benchmark::kMillisecond)->UseRealTime();

// Convergence basin: 20 random horizontal offsets of length range(2)/10 m
// plus a random yaw of ±range(3)°; fraction recovered within 5 cm / 0.2°.
void BM_Basin(benchmark::State& state) {
  const bool hard = state.range(0) != 0;
  const bool nb8 = state.range(1) != 0;
  const double offset = static_cast<double>(state.range(2)) / 10.0;
  const double yaw = static_cast<double>(state.range(3));
  RegistrationConfig cfg;
  cfg.association.type = hard ? AssociationType::kHard : AssociationType::kSoft;
  cfg.association.neighbourhood = nb8 ? Neighbourhood::kCells8 : Neighbourhood::kCells27;
  const auto T_true = testing::make_pose({0.0, 0.0, 0.0}, 0.0, 0.0, 0.0);
  const SurfelMap scene = scene_map(T_true);
  double rate = 0.0;
  for (auto _ : state) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> A(0.0, 2.0 * M_PI), Y(-yaw, yaw);
    int ok = 0;
    const int trials = 20;
    for (int i = 0; i < trials; ++i) {
      const double a = A(rng);
      const auto T0 = testing::make_pose({offset * std::cos(a), offset * std::sin(a), 0.0}, 0, 0, Y(rng));
      const auto r = register_surfels(world().model, scene, T0, cfg);
      ok += (r.T_model_scene.translation() - T_true.translation()).norm() < 0.05 &&
            testing::rotation_error_deg(r.T_model_scene, T_true) < 0.2;
    }
    rate = static_cast<double>(ok) / trials;
  }
  state.counters["success_rate"] = rate;
  state.SetLabel(std::string(hard ? "hard" : "soft") + (nb8 ? "/cells8" : "/cells27"));
}
BENCHMARK(BM_Basin)
    ->ArgNames({"hard", "cells8", "offset_dm", "yaw_deg"})
    ->ArgsProduct({{0, 1}, {0, 1}, {20, 40, 60, 80}, {5}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace georeg::surfel

BENCHMARK_MAIN();
