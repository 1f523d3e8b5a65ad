#pragma once
// CityJSON 1.0 / 1.1 / 2.0 and CityJSONSeq (.jsonl) reader ([P] III-A).
//
// - "transform" (scale, translate) applied when present (1.1+ mandatory,
//   1.0 optional: raw coordinates otherwise).
// - Geometry types MultiSurface, CompositeSurface, Solid, CompositeSolid,
//   MultiSolid; GeometryInstance (templates) is ignored and counted in
//   ReadStats::notes["geometry_templates_ignored"].
// - LoD: per city object the geometry with the highest LoD <= max_lod is
//   taken (all geometries of that LoD). BuildingParts (children) are read as
//   their own objects; a parent without geometry contributes nothing.
// - semantics: surfaces[] + values (nested like the boundaries, null allowed)
//   WallSurface -> kWall, RoofSurface/OuterCeilingSurface -> kRoof,
//   GroundSurface/OuterFloorSurface -> kGround, ClosureSurface -> kClosure,
//   anything else / null -> kOther.
// - Polygon ids "<objectid>/<geometry index>/<surface index>" (surface index
//   counted over the flattened boundaries of that geometry).
// - referenceSystem "urn:ogc:def:crs:EPSG::7415" (1.0) and
//   "https://www.opengis.net/def/crs/EPSG/0/7415" (1.1+).
#include <string>

#include "georeg/model/city_model.h"
#include "georeg/model/reader_options.h"

namespace georeg::model {

/// Reads a .json / .city.json (CityJSON) or .jsonl (CityJSONSeq) file.
CityModel read_cityjson(const std::string& path, const ReaderOptions& options = {});

/// Same, from memory; `name` names the input in errors. A text whose first
/// line is a CityJSON header followed by CityJSONFeature lines is read as CityJSONSeq.
CityModel read_cityjson_string(const std::string& text, const std::string& name,
                               const ReaderOptions& options = {});

/// Reads CityGML or CityJSON, chosen by extension (.gml/.xml/.citygml vs
/// .json/.jsonl) or, if ambiguous, by sniffing the first bytes ('<' vs '{').
CityModel read_city_model(const std::string& path, const ReaderOptions& options = {});

}  // namespace georeg::model
