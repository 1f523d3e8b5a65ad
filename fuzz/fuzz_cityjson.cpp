// libFuzzer target: CityJSON / CityJSONSeq reader + triangulation of what it read.
// The only accepted failure is georeg::InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/model/cityjson_reader.h"
#include "georeg/model/triangulate.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  georeg::set_log_level("off");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = georeg::model::read_cityjson_string(text, "fuzz.json");
    georeg::model::TriangulationStats stats;
    for (const auto& p : model.polygons) georeg::model::triangulate(p, &stats);
  } catch (const georeg::InputError&) {
  }
  return 0;
}
