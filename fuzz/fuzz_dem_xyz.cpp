// libFuzzer target: the XYZ DEM reader (model/dem.h) on arbitrary bytes. Only
// georeg::InputError may escape (grids capped at 1e6 cells); what is read must
// be a consistent grid whose heights are finite or NoData (NaN), and the
// bilinear interpolation must return a data cell's own height at its centre.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <algorithm>
#include <string>

#include "georeg/common/error.h"
#include "georeg/model/dem.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  georeg::model::DemConfig cfg;
  cfg.max_cells = 1.0e6;
  georeg::model::Dem dem;
  try {
    dem = georeg::model::read_xyz_dem_string(text, "fuzz.xyz", cfg);
  } catch (const georeg::InputError&) {
    return 0;
  }
  if (dem.cols <= 0 || dem.rows <= 0) std::abort();
  if (dem.z.size() != static_cast<std::size_t>(dem.cols) * static_cast<std::size_t>(dem.rows)) std::abort();
  if (!(dem.cell_x > 0.0) || !(dem.cell_y > 0.0)) std::abort();
  double scale = 1.0;  // interpolation at a centre may pick up ~1e-10 of a neighbour
  for (const float v : dem.z)
    if (!std::isnan(v)) scale = std::max(scale, std::abs(static_cast<double>(v)));
  for (int r = 0; r < dem.rows; ++r)
    for (int c = 0; c < dem.cols; ++c) {
      const float v = dem.at(c, r);
      if (std::isinf(v)) std::abort();
      if (std::isnan(v)) continue;
      // Only where doubles resolve the cell centre (tiny cells at huge coordinates do not).
      const double fc = (dem.center_x(c) - dem.x_min) / dem.cell_x - 0.5;
      const double fr = (dem.y_max - dem.center_y(r)) / dem.cell_y - 0.5;
      if (std::abs(fc - c) > 1e-9 || std::abs(fr - r) > 1e-9) continue;
      const double h = dem.height_at(dem.center_x(c), dem.center_y(r));
      if (!(std::abs(h - v) <= 1e-6 * scale)) std::abort();
    }
  return 0;
}
