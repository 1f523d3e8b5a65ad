#pragma once
// CityGML 1.0 / 2.0 reader on libcitygml 2.4.3 ([P] III-A).
//
// Semantic mapping (bldg: boundary surfaces of CityGML 1.0/2.0):
//   WallSurface, InteriorWallSurface(skipped: interior)  -> kWall
//   RoofSurface, OuterCeilingSurface                      -> kRoof
//   GroundSurface, OuterFloorSurface                      -> kGround
//   ClosureSurface                                        -> kClosure (skipped by default)
//   faces of lod1/lod2 Solid/MultiSurface not inside any boundary surface -> kOther
// Every polygon counts once: child boundary surfaces and BuildingParts are
// walked before the building's own geometry, and a polygon whose gml:id was
// already kept is skipped (ReadStats::duplicates_skipped), so xlinked
// lod2Solid faces keep the type of their boundary surface.
// Untrusted input: the file passes xml_guard (no DTD / entities, well-formed)
// before libcitygml sees it. CityGML 3.0 is refused with an InputError.
#include <string>

#include "georeg/model/city_model.h"
#include "georeg/model/reader_options.h"

namespace georeg::model {

/// Reads a CityGML 1.0 or 2.0 file. Throws InputError for unreadable, unsafe,
/// malformed or CityGML 3.0 files.
CityModel read_citygml(const std::string& path, const ReaderOptions& options = {});

/// Same, from a buffer in memory; `name` is used in error messages (fuzzing, tests).
CityModel read_citygml_string(const std::string& text, const std::string& name,
                              const ReaderOptions& options = {});

}  // namespace georeg::model
