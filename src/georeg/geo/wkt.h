#pragma once
// CRS definitions as WKT, for writers that embed them (LAS 1.4 OGC WKT VLR,
// GeoTIFF, .prj files).
#include <string>

namespace georeg::geo {

enum class WktFlavor {
  kWkt1Gdal,  ///< OGC WKT 1 as GDAL writes it (LAS 1.4, GeoTIFF, most readers)
  kWkt1Esri,  ///< ESRI WKT 1 (.prj files)
  kWkt2,      ///< ISO 19162:2019 WKT 2
};

/// WKT of an EPSG code (projected, geographic, vertical or compound).
/// Throws InputError (field 'epsg') for an unknown code.
std::string epsg_to_wkt(int epsg, WktFlavor flavor = WktFlavor::kWkt1Gdal);
/// WKT of any CRS name parse_srs_name() accepts; a named vertical CRS makes
/// it a compound CRS.
std::string crs_to_wkt(const std::string& srs_name, WktFlavor flavor = WktFlavor::kWkt1Gdal);

}  // namespace georeg::geo
