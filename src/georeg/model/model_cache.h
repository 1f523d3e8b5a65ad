#pragma once
// On-disk model cache and the outputs of `georeg model build`.
//
// Cache layout (little-endian), file DIR/model.georeg:
//   "GEOREGMC" (8 bytes) | u32 format version | u32 byte-order mark 0x01020304
//   | u64 n + n bytes JSON summary (CRS, origin, bounds, statistics; the same
//     object as model.json)
//   | f64 origin[3] | f64 bounds_map min[3] max[3]
//   | height map: f64 x_min, y_min, cell | i32 nx, ny | f32 heights[nx·ny] (NaN = empty)
//   | surfel map (surfel::SurfelMap::serialize, CellData::kDrop: loads read-only)
//   | "GEOREGND" (8 bytes)
// A different format version, a foreign file or a truncated one is an
// InputError naming the file and the byte offset / field.
#include <cstdint>
#include <string>

#include "georeg/model/model_builder.h"
#include "georeg/model/raster_io.h"

namespace georeg::model {

inline constexpr std::uint32_t kModelCacheVersion = 2;  ///< 2: surfel map without cell accumulators
inline constexpr const char* kModelCacheFileName = "model.georeg";

/// Writes the cache (the sample cloud is not part of it).
void save_model_cache(const std::string& path, const BuiltModel& model);

/// Reads a cache written by save_model_cache. Throws InputError for a missing
/// file, a foreign file (magic), a format version other than
/// kModelCacheVersion, or truncated / inconsistent content.
BuiltModel load_model_cache(const std::string& path);

/// `path` itself when it is a file, else path/model.georeg.
std::string model_cache_path(const std::string& dir_or_file);

struct ModelOutputOptions {
  bool geotiff = true;     ///< height_map.tif
  bool png = true;         ///< height_map.png
  std::string cloud;       ///< "" (none), "ply" or "las": model_cloud.<ext> (needs BuiltModel::cloud)
  GeoTiffConfig tiff;
  PngPreviewConfig preview;
};

struct ModelOutputs {
  std::string cache, geotiff, png, json, cloud;  ///< paths written ("" = not written)
};

/// Writes DIR/model.georeg, height_map.tif (world CRS geotransform, NoData),
/// height_map.png (preview with colour bar), model.json and optionally the
/// cloud; creates DIR.
ModelOutputs write_model_outputs(const BuiltModel& model, const std::string& dir, const ModelOutputOptions& options = {});

/// The human-readable summary written as model.json (CRS, origin, bounds,
/// counts per surface type, samples, surfels per level, height map, memory,
/// skipped / degenerate / non-planar counts, DEM holes, per-file figures).
std::string model_summary_json(const BuiltModel& model);

/// The same as text, for `georeg model info`.
std::string model_info_text(const BuiltModel& model);

}  // namespace georeg::model
