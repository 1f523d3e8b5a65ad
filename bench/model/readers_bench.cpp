// Reading and triangulating the real model files ([P] III-A input stage).
#include <benchmark/benchmark.h>

#include <string>

#include "georeg/common/log.h"
#include "georeg/model/citygml_reader.h"
#include "georeg/model/cityjson_reader.h"
#include "georeg/model/triangulate.h"
#include "georeg/model/xml_guard.h"
#include "georeg/model/model_file.h"

namespace {

const std::string kData = GEOREG_SHARED_DATA_DIR;

void quiet() { georeg::set_log_level("warn"); }

void BM_ReadCityGml(benchmark::State& state, const std::string& file) {
  quiet();
  std::size_t polygons = 0;
  for (auto _ : state) {
    const auto m = georeg::model::read_citygml(kData + "/citygml/" + file);
    polygons = m.polygons.size();
    benchmark::DoNotOptimize(polygons);
  }
  state.counters["polygons"] = static_cast<double>(polygons);
}

void BM_ReadCityJson(benchmark::State& state, const std::string& file) {
  quiet();
  std::size_t polygons = 0;
  for (auto _ : state) {
    const auto m = georeg::model::read_cityjson(kData + "/cityjson/" + file);
    polygons = m.polygons.size();
    benchmark::DoNotOptimize(polygons);
  }
  state.counters["polygons"] = static_cast<double>(polygons);
}

void BM_XmlGuardNrw(benchmark::State& state) {
  const std::string text = georeg::model::read_model_file(kData + "/citygml/LoD2_32_356_5655_1_NW.gml", 0);
  for (auto _ : state) benchmark::DoNotOptimize(georeg::model::check_untrusted_xml(text, "nrw").elements);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_TriangulateNrw(benchmark::State& state) {
  quiet();
  const auto m = georeg::model::read_citygml(kData + "/citygml/LoD2_32_356_5655_1_NW.gml");
  std::size_t triangles = 0;
  for (auto _ : state) {
    triangles = georeg::model::triangulate(m.polygons).size();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

BENCHMARK_CAPTURE(BM_ReadCityGml, nrw_koeln_3MB, std::string("LoD2_32_356_5655_1_NW.gml"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadCityGml, berlin, std::string("berlin_open_data_sample_data.citygml"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadCityJson, zurich, std::string("zurich_subset_lod2.json"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_XmlGuardNrw)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TriangulateNrw)->Unit(benchmark::kMillisecond);

}  // namespace
