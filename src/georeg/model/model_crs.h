#pragma once
// The CRS of a model as found in its file (srsName / referenceSystem).
#include <string>

#include "georeg/model/city_model.h"
#include "georeg/model/reader_options.h"

namespace georeg::model {

/// Sets model.crs_source to `found` and model.crs to its horizontal EPSG code
/// ("EPSG:25832") parsed with geo::parse_srs_name. options.crs_override wins
/// when set (and must parse). A CRS that is missing or does not parse leaves
/// crs empty, logs a warning and sets notes["crs_missing"] /
/// notes["crs_unrecognised"]: the file is still usable with an override.
void set_model_crs(CityModel& model, const std::string& found, const ReaderOptions& options,
                   const std::string& source);

}  // namespace georeg::model
