#pragma once
// Raw GNSS fixes of a dataset (gnss.csv: EPSG:4979 lat, lon, ellipsoidal h with
// the receiver's ENU variances) as d_a,p inputs in the map frame ([P] III-E):
// world CRS via PROJ (geo/converter.h, heights as configured there), minus the
// dataset origin, minus the antenna lever arm rotated by the attitude
// (attitude.csv is body -> ENU; the map is grid north: R_map_body = Rz(gamma)
// R_enu_body with the meridian convergence gamma). The ENU covariance is
// rotated into the map axes the same way.
#include <cstddef>
#include <string>
#include <vector>

#include "georeg/geo/converter.h"
#include "georeg/graph/inputs.h"
#include "georeg/io/dataset.h"

namespace georeg::graph {

struct GnssInputConfig {
  geo::GeoConfig geo;               ///< GNSS CRS and the ellipsoidal -> world height conversion
  double max_attitude_gap_s = 1.0;  ///< interpolate the attitude for the lever arm over at most this gap [s]
};
template <class V>
void describe(V& v, GnssInputConfig& c) {
  v.section("geo", c.geo, "GNSS -> world CRS conversion (PROJ)");
  v.field("max_attitude_gap_s", c.max_attitude_gap_s,
          "interpolate attitude.csv for the lever arm only across gaps up to this [s]; beyond, the body is "
          "taken as level").range(0.0, 1e6);
}

struct GnssInputStats {
  std::size_t fixes = 0;               ///< rows of gnss.csv (with a fix)
  std::size_t no_fix = 0;              ///< status no-fix rows skipped (plus those the reader dropped)
  std::size_t level_lever_arm = 0;     ///< lever arm applied without attitude (body taken as level)
  std::vector<std::string> warnings;
};

/// The dataset's fixes in the map frame (body position), one per fix row
/// with status >= 0.
std::vector<AbsolutePositionInput> gnss_to_map(const io::Dataset& dataset, const GnssInputConfig& config,
                                               GnssInputStats* stats = nullptr);

}  // namespace georeg::graph
