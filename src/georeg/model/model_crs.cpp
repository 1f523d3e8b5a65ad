#include "georeg/model/model_crs.h"

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/geo/srs.h"

namespace georeg::model {

void set_model_crs(CityModel& model, const std::string& found, const ReaderOptions& options,
                   const std::string& source) {
  model.crs_source = found;
  if (!options.crs_override.empty()) {
    model.crs = geo::parse_srs_name(options.crs_override, "crs_override").normalized;
    return;
  }
  if (found.empty()) {
    model.crs.clear();
    model.stats.notes["crs_missing"] = 1;
    spdlog::warn("{}: no srsName / referenceSystem in the file; set crs_override", source);
    return;
  }
  try {
    model.crs = geo::parse_srs_name(found, source).normalized;
  } catch (const InputError& e) {
    model.crs.clear();
    model.stats.notes["crs_unrecognised"] = 1;
    spdlog::warn("{}: CRS '{}' not recognised ({}); set crs_override", source, found, e.message());
  }
}

}  // namespace georeg::model
