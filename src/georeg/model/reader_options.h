#pragma once
// Options shared by the CityGML and CityJSON readers ([P] III-A).
#include <string>

namespace georeg::model {

/// What a reader keeps. Defaults follow [P] III-A: Wall, Roof and Ground
/// surfaces of the highest LoD <= 2 of every building.
struct ReaderOptions {
  /// Keep ClosureSurface polygons (virtual faces closing a solid). They are
  /// skipped by default and counted in ReadStats::closure_skipped.
  bool keep_closure = false;
  /// Keep polygons without a Wall/Roof/Ground/Closure semantic as
  /// SurfaceType::kOther (e.g. untyped solid faces); the mapping of the other
  /// CityGML/CityJSON types is documented in citygml_reader.h / cityjson_reader.h.
  bool keep_untyped = true;
  /// CityJSON: highest LoD <= max_lod is taken per object (e.g. 2.2 over 2.0,
  /// 2 over 1.2). CityGML: the reader keeps LoD 0..max_lod geometries of
  /// LoD2 boundary surfaces and solids (libcitygml's getLOD()).
  double max_lod = 2.9;
  /// Override the CRS found in the file (e.g. "EPSG:25832"); empty = use the file's.
  std::string crs_override;
  /// A vertex farther than this from the polygon's best-fit plane makes the
  /// polygon count as non-planar [m] (it is still kept and triangulated).
  double planarity_tolerance_m = 0.05;
  /// Refuse files larger than this (untrusted input) [MiB]; 0 = no limit.
  double max_file_mib = 4096.0;
};

template <class V>
void describe(V& v, ReaderOptions& c) {
  v.field("keep_closure", c.keep_closure,
          "keep ClosureSurface polygons (virtual, skipped and counted by default)");
  v.field("keep_untyped", c.keep_untyped,
          "keep polygons without a Wall/Roof/Ground semantic as type 'other'");
  v.field("max_lod", c.max_lod,
          "highest level of detail taken per object (CityJSON '2.2' <= 2.9 etc.) ([P] III-A: LoD2)");
  v.field("crs_override", c.crs_override, "CRS to use instead of the file's srsName/referenceSystem");
  v.field("planarity_tolerance_m", c.planarity_tolerance_m,
          "max vertex distance to the best-fit plane before a polygon counts as non-planar [m]");
  v.field("max_file_mib", c.max_file_mib, "refuse model files larger than this [MiB]; 0 = no limit");
}

}  // namespace georeg::model
