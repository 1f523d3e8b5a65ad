// libFuzzer target: srsName / referenceSystem parsing (geo::parse_srs_name) on
// arbitrary text. Only georeg::InputError may escape; a parsed name's
// compound() form must parse back to the same EPSG codes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "georeg/common/error.h"
#include "georeg/geo/srs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;  // srsNames are short; PROJ database look-ups dominate
  const std::string text(reinterpret_cast<const char*>(data), size);
  georeg::geo::SrsInfo info;
  try {
    info = georeg::geo::parse_srs_name(text, "fuzz");
  } catch (const georeg::InputError&) {
    return 0;
  }
  const georeg::geo::SrsInfo again = georeg::geo::parse_srs_name(info.compound(), "compound");
  if (again.horizontal_epsg != info.horizontal_epsg || again.vertical_epsg != info.vertical_epsg) std::abort();
  return 0;
}
