#pragma once
// CityGML 2.0 LoD2 writer (bldg:Building with bldg:boundedBy Wall/Roof/
// GroundSurface, lod2MultiSurface of gml:Polygon with gml:id, srsName on the
// envelope), readable by libcitygml and so by model::read_citygml.
#include <string>
#include <vector>

#include "georeg/model/city_model.h"

namespace georeg::sim {

struct CityGmlWriterOptions {
  bool write_solid = false;  ///< also a bldg:lod2Solid whose faces xlink the boundary surfaces' polygons (NRW style)
  int precision_mm = 1;      ///< coordinates are written rounded to this many millimetres (1 = mm)
};

/// Writes polygons (world CRS) grouped by Polygon::building into one CityGML
/// 2.0 file. Polygons without an id get "<building>_p<n>". Closure / other
/// surfaces are written as bldg:ClosureSurface / plain faces of lod2MultiSurface.
/// Throws std::runtime_error when the file cannot be written.
void write_citygml(const std::string& path, const std::vector<model::Polygon>& polygons, const std::string& crs,
                   const CityGmlWriterOptions& options = {});

/// The same document as a string.
std::string citygml_string(const std::vector<model::Polygon>& polygons, const std::string& crs,
                           const CityGmlWriterOptions& options = {});

}  // namespace georeg::sim
