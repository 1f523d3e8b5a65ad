#include "georeg/sim/dem_writer.h"

#include <cmath>
#include <stdexcept>

#include "georeg/model/raster_io.h"

namespace georeg::sim {

void write_dem_geotiff(const std::string& path, const model::Dem& dem, const std::string& crs) {
  if (dem.empty()) throw std::runtime_error("write_dem_geotiff: empty DEM for " + path);
  if (std::abs(dem.cell_x - dem.cell_y) > 1e-9 * dem.cell_x)
    throw std::runtime_error("write_dem_geotiff: non-square cells are not supported (" + path + ")");
  model::RasterView v;
  v.data = dem.z.data();
  v.cols = dem.cols;
  v.rows = dem.rows;
  v.x_min = dem.x_min;
  v.y_min = dem.y_min();
  v.cell = dem.cell_x;
  v.row0_south = false;  // model::Dem: row 0 is the northern row
  model::write_geotiff(path, v, crs);
}

}  // namespace georeg::sim
