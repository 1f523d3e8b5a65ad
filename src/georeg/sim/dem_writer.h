#pragma once
// The model DEM as a GeoTIFF (GDAL: CRS + north-up geotransform, float32).
#include <string>

#include "georeg/model/dem.h"

namespace georeg::sim {

/// Writes `dem` (world CRS) to a float32 GeoTIFF with the CRS `crs` (e.g.
/// "EPSG:25832") and NoData for NaN cells. Throws std::runtime_error on failure.
void write_dem_geotiff(const std::string& path, const model::Dem& dem, const std::string& crs);

}  // namespace georeg::sim
