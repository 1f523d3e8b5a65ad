// Model build benchmarks ([P] III-A; issue 3 performance): the NRW Köln tile
// (1 km², 201 buildings) with a 1 m DEM over the same km², and loading its cache.
//
// The DEM is generated here (no public 1 m DGM in the shared data): the mean
// height of the tile's building ground-surface vertices per 50 m block,
// empty blocks filled from their neighbours, bilinearly interpolated to 1 m
// cells and written as GeoTIFF to $TMPDIR/georeg_bench/koeln_dem_1m.tif, where
// the CLI run of BENCHMARKS.md picks it up.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "georeg/common/log.h"
#include "georeg/model/citygml_reader.h"
#include "georeg/model/model_builder.h"
#include "georeg/model/model_cache.h"
#include "georeg/model/raster_io.h"

namespace {

namespace fs = std::filesystem;
using namespace georeg::model;

const std::string kKoeln = std::string(GEOREG_SHARED_DATA_DIR) + "/citygml/LoD2_32_356_5655_1_NW.gml";

fs::path bench_dir() {
  const char* tmp = std::getenv("TMPDIR");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / "georeg_bench";
  fs::create_directories(dir);
  return dir;
}

/// Writes the 1 m DEM of the Köln tile (see the file comment) unless it exists.
std::string koeln_dem() {
  const std::string path = (bench_dir() / "koeln_dem_1m.tif").string();
  if (fs::exists(path)) return path;
  const CityModel m = read_citygml(kKoeln);
  constexpr double x0 = 356000.0, y0 = 5655000.0, size = 1000.0, block = 50.0;
  constexpr int nb = static_cast<int>(size / block);
  std::vector<double> sum(nb * nb, 0.0);
  std::vector<int> cnt(nb * nb, 0);
  for (const Polygon& p : m.polygons) {
    if (p.type != SurfaceType::kGround) continue;
    for (const auto& v : p.rings[0]) {
      const int bx = static_cast<int>((v.x() - x0) / block), by = static_cast<int>((v.y() - y0) / block);
      if (bx < 0 || by < 0 || bx >= nb || by >= nb) continue;
      sum[by * nb + bx] += v.z();
      cnt[by * nb + bx] += 1;
    }
  }
  std::vector<double> h(nb * nb, std::nan(""));
  for (int i = 0; i < nb * nb; ++i)
    if (cnt[i] > 0) h[i] = sum[i] / cnt[i];
  for (bool changed = true; changed;) {  // fill empty blocks from their neighbours
    changed = false;
    std::vector<double> next = h;
    for (int by = 0; by < nb; ++by)
      for (int bx = 0; bx < nb; ++bx) {
        if (!std::isnan(h[by * nb + bx])) continue;
        double s = 0.0;
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = bx + dx, y = by + dy;
            if (x < 0 || y < 0 || x >= nb || y >= nb || std::isnan(h[y * nb + x])) continue;
            s += h[y * nb + x];
            ++n;
          }
        if (n > 0) next[by * nb + bx] = s / n, changed = true;
      }
    h.swap(next);
  }
  const int n = static_cast<int>(size);
  std::vector<float> z(static_cast<std::size_t>(n) * n);
  for (int r = 0; r < n; ++r)  // row 0 = south
    for (int c = 0; c < n; ++c) {
      const double fx = std::clamp((c + 0.5) / block - 0.5, 0.0, nb - 1.0);
      const double fy = std::clamp((r + 0.5) / block - 0.5, 0.0, nb - 1.0);
      const int ix = std::min(static_cast<int>(fx), nb - 2), iy = std::min(static_cast<int>(fy), nb - 2);
      const double tx = fx - ix, ty = fy - iy;
      const double v = (1 - tx) * (1 - ty) * h[iy * nb + ix] + tx * (1 - ty) * h[iy * nb + ix + 1] +
                       (1 - tx) * ty * h[(iy + 1) * nb + ix] + tx * ty * h[(iy + 1) * nb + ix + 1];
      z[static_cast<std::size_t>(r) * n + c] = static_cast<float>(v);
    }
  write_geotiff(path, RasterView{z.data(), n, n, x0, y0, 1.0, true}, "EPSG:25832");
  return path;
}

ModelSources koeln_sources() {
  ModelSources s;
  s.citygml = {kKoeln};
  s.dem = {koeln_dem()};
  s.quiet = true;
  return s;
}

void report(benchmark::State& state, const BuiltModel& m) {
  const ModelStats& st = m.stats;
  state.counters["samples"] = static_cast<double>(st.samples);
  state.counters["dem_samples"] = static_cast<double>(st.sampling.dem_samples);
  state.counters["triangle_samples"] = static_cast<double>(st.sampling.triangle_samples);
  for (std::size_t l = 0; l < st.surfels.size(); ++l)
    state.counters["surfels_" + std::to_string(st.surfel_cell_sizes[l]).substr(0, 4) + "m"] =
        static_cast<double>(st.surfels[l]);
  state.counters["hm_cells"] = static_cast<double>(m.height_map.nx()) * m.height_map.ny();
  state.counters["memory_MiB"] = static_cast<double>(st.memory_bytes) / (1024.0 * 1024.0);
}

void BM_ModelBuildKoeln(benchmark::State& state) {
  georeg::set_log_level("warn");
  const ModelSources src = koeln_sources();
  for (auto _ : state) {
    BuiltModel m = build_model(src);
    benchmark::DoNotOptimize(m.stats.samples);
    state.PauseTiming();
    report(state, m);
    state.ResumeTiming();
  }
}
BENCHMARK(BM_ModelBuildKoeln)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();

void BM_ModelCacheLoadKoeln(benchmark::State& state) {
  georeg::set_log_level("warn");
  const std::string path = (bench_dir() / "koeln_model.georeg").string();
  if (!fs::exists(path)) save_model_cache(path, build_model(koeln_sources()));
  for (auto _ : state) {
    BuiltModel m = load_model_cache(path);
    benchmark::DoNotOptimize(m.surfels.num_levels());
  }
  state.counters["file_MiB"] = static_cast<double>(fs::file_size(path)) / (1024.0 * 1024.0);
}
BENCHMARK(BM_ModelCacheLoadKoeln)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5)->UseRealTime();

}  // namespace
