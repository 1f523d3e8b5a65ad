#pragma once
// What both readers do with a polygon once its rings are known.
#include "georeg/model/city_model.h"
#include "georeg/model/reader_options.h"

namespace georeg::model {

/// Appends `polygon` to model.polygons unless it is a closure surface
/// (options.keep_closure), untyped (options.keep_untyped), has non-finite
/// coordinates or is degenerate (< 3 distinct exterior vertices, zero area);
/// counts what it skips in model.stats, counts non-planar polygons (kept).
/// Holes with < 3 distinct vertices are dropped (notes["degenerate_holes_dropped"]).
/// Returns true when the polygon was kept.
bool keep_polygon(Polygon&& polygon, const ReaderOptions& options, CityModel& model);

/// Number of distinct consecutive vertices of a ring (closing copy ignored).
std::size_t distinct_vertices(const std::vector<Eigen::Vector3d>& ring);

}  // namespace georeg::model
