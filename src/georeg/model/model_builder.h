#pragma once
// The model build pipeline ([P] III-A, Fig. 5): CityGML / CityJSON files →
// polygons → triangles → samples (+ DEM samples, + ALS roof fallback) →
// surfel map (streamed, nothing held) + 2D max-height map.
//
// CRS rules: the world CRS is `crs` when given, else the first CRS any input
// declares (model files first, then DEMs, then LAS files). A file declaring
// another CRS is an InputError (a DEM may be warped instead, dem.reproject);
// a file declaring none is taken to be in the world CRS, and is an InputError
// asking for --crs when there is no world CRS at all.
// Frame: everything is built in the map frame, world − origin; the origin
// defaults to the lower-left corner of all inputs rounded down to
// origin_step_m (x, y and z).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "georeg/model/als_roofs.h"
#include "georeg/model/city_model.h"
#include "georeg/model/dem.h"
#include "georeg/model/height_map.h"
#include "georeg/model/reader_options.h"
#include "georeg/model/sampling.h"
#include "georeg/model/triangulate.h"
#include "georeg/sensors/point_cloud.h"
#include "georeg/surfel/surfel_map.h"

namespace georeg::model {

/// Surfel levels for the model map. The [P] III-A sampling (DEM at 0.1 m^2
/// cells, triangles split to <= 0.1 m^2, vertices kept) gives noise-free
/// samples at ~10 points/m^2 on the ground (9-16 per 1 m cell) and ~5-6 per m^2
/// on walls. Hence min_points 5 (the points lie exactly on the model planes,
/// so few suffice) so that 1 m wall cells become surfels, and no 0.5 m level
/// (<= 2.5 points per cell: no surfels, ~0.5 GB of empty cells per km^2).
inline surfel::SurfelMapConfig model_surfel_defaults() {
  surfel::SurfelMapConfig c;
  c.cell_sizes_m = {4.0, 2.0, 1.0};
  c.min_points = 5;
  return c;
}

struct ModelBuildConfig {
  ReaderOptions reader;
  TriangulationConfig triangulation;
  SamplingConfig sampling;
  DemConfig dem;
  HeightMapConfig height_map;
  AlsConfig als;
  surfel::SurfelMapConfig surfels = model_surfel_defaults();
  /// Default origin: lower-left corner of the inputs rounded down to this [m] (DESIGN.md §2).
  double origin_step_m = 100.0;
  /// Samples are handed to the surfel map in batches of this many points.
  int stream_batch = 1 << 16;
};

template <class V>
void describe(V& v, ModelBuildConfig& c) {
  v.section("reader", c.reader, "CityGML / CityJSON reading");
  v.section("triangulation", c.triangulation, "polygon triangulation");
  v.section("sampling", c.sampling, "[P] III-A model sampling");
  v.section("dem", c.dem, "DEM reading, mosaicking and hole filling");
  v.section("height_map", c.height_map, "[P] III-D 2D max-height map");
  v.section("als", c.als, "[P] III-A ALS roof fallback");
  v.section("surfels", c.surfels,
            "model surfel map (MARS); model defaults: levels 4/2/1 m, min_points 5 (see model_surfel_defaults)");
  v.field("origin_step_m", c.origin_step_m, "default map origin: inputs' lower-left corner rounded down to this [m]")
      .range(1e-3, 1e6);
  v.field("stream_batch", c.stream_batch, "samples per batch streamed into the surfel map").range(1, 1 << 26);
}

/// What to build from.
struct ModelSources {
  std::vector<std::string> citygml;   ///< CityGML 1.0/2.0 files
  std::vector<std::string> cityjson;  ///< CityJSON / CityJSONSeq files
  std::vector<std::string> dem;       ///< GeoTIFF / ASCII grid / XYZ tiles
  std::vector<std::string> als;       ///< LAS files (roof class → fallback buildings)
  std::string crs;                    ///< world CRS ("EPSG:25832"); empty = from the files
  std::optional<Eigen::Vector3d> origin;  ///< map origin (world); empty = default
  bool keep_cloud = false;            ///< also return every sample (BuiltModel::cloud)
  bool quiet = false;                 ///< no progress lines
};

/// One input file as seen by the build.
struct InputFileStats {
  std::string path;
  std::string kind;   ///< citygml, cityjson, dem, als
  std::string crs;    ///< as declared ("" = none)
  std::size_t items = 0;  ///< polygons / DEM cells with data / points
  double seconds = 0.0;
};

struct ModelStats {
  std::vector<InputFileStats> files;
  ReadStats read;  ///< summed over the model files
  std::size_t polygons_per_type[kNumSurfaceTypes] = {};
  double area_per_type_m2[kNumSurfaceTypes] = {};
  TriangulationStats triangulation;
  SamplingStats sampling;
  std::size_t dem_cols = 0, dem_rows = 0;
  double dem_cell_m = 0.0;
  std::size_t dem_valid_cells = 0;
  DemHoles dem_holes;
  AlsStats als;
  std::size_t samples = 0;  ///< every sample streamed into the surfel map
  std::vector<double> surfel_cell_sizes;
  std::vector<std::size_t> surfel_cells, surfels;  ///< per level
  std::size_t height_map_filled = 0;
  std::size_t memory_bytes = 0;  ///< surfel map + height map
  double seconds = 0.0;          ///< whole build
  std::map<std::string, double> stage_seconds;
};

struct BuiltModel {
  std::string crs;      ///< world CRS as given / found, e.g. "EPSG:25832"
  std::string crs_wkt;  ///< the same as WKT (for GeoTIFF, LAS)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< map origin in the world CRS
  Eigen::AlignedBox3d bounds_map;  ///< of all samples, map frame
  surfel::SurfelMap surfels;
  HeightMap height_map;
  ModelStats stats;
  /// Every sample (map frame, label ground/building) when keep_cloud was set.
  sensors::PointCloud cloud;
  std::vector<std::uint8_t> cloud_source;  ///< SampleSource per cloud point
};

/// Builds the model. Throws InputError for bad or inconsistent inputs.
BuiltModel build_model(const ModelSources& sources, const ModelBuildConfig& config = {});

/// Label of a sample for the cloud output (DESIGN.md §5): DEM and building
/// ground surfaces → ground, everything else → building.
sensors::Label sample_label(SampleSource s);

}  // namespace georeg::model
