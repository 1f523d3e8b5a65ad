#pragma once
// The model files of a simulated city, as a dataset's truth/model/ folder
// holds them (DESIGN.md §5): city.gml (CityGML 2.0 LoD2), dem.tif (GeoTIFF),
// als.las (ALS of the TRUE world, LAS classes 2 ground / 6 roof / 5 vegetation).
#include <cstdint>
#include <string>

#include "georeg/sim/als_writer.h"
#include "georeg/sim/city_generator.h"
#include "georeg/sim/citygml_writer.h"
#include "georeg/sim/raycaster.h"

namespace georeg::sim {

struct CityFiles {
  std::string citygml, dem, als;  ///< paths written ("" when left out)
};

struct CityFilesConfig {
  bool citygml = true;
  bool dem = true;
  bool als = true;
  AlsConfig als_config;
  CityGmlWriterOptions citygml_options;
};

/// Writes <dir>/city.gml, <dir>/dem.tif and <dir>/als.las (creating dir).
/// The ALS is scanned from `truth` (the world the LiDAR sees); when truth is
/// null a world is built with WorldConfig{} and `seed` first. Throws
/// std::runtime_error for unwritable paths.
CityFiles write_city_files(const City& city, const std::string& dir, const RayCaster* truth = nullptr,
                           const CityFilesConfig& config = {}, std::uint64_t seed = 0);

}  // namespace georeg::sim
