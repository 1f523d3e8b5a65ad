#include "georeg/model/polygon_filter.h"

#include "georeg/model/polygon_area.h"

namespace georeg::model {

std::size_t distinct_vertices(const std::vector<Eigen::Vector3d>& ring) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ring[i] != ring[(i + 1) % ring.size()]) ++n;
  return n;
}

bool keep_polygon(Polygon&& polygon, const ReaderOptions& options, CityModel& model) {
  ReadStats& st = model.stats;
  if (polygon.type == SurfaceType::kClosure && !options.keep_closure) {
    ++st.closure_skipped;
    return false;
  }
  if (polygon.type == SurfaceType::kOther && !options.keep_untyped) {
    ++st.notes["untyped_skipped"];
    return false;
  }
  for (const auto& r : polygon.rings)
    for (const auto& v : r)
      if (!v.allFinite()) {
        ++st.degenerate_skipped;
        ++st.notes["non_finite_skipped"];
        return false;
      }
  if (polygon.rings.empty() || distinct_vertices(polygon.rings[0]) < 3) {
    ++st.degenerate_skipped;
    return false;
  }
  for (std::size_t r = polygon.rings.size() - 1; r >= 1; --r)
    if (distinct_vertices(polygon.rings[r]) < 3) {
      polygon.rings.erase(polygon.rings.begin() + static_cast<std::ptrdiff_t>(r));
      ++st.notes["degenerate_holes_dropped"];
    }
  if (!(polygon_area(polygon) > 0.0)) {
    ++st.degenerate_skipped;
    return false;
  }
  if (polygon_planarity_error(polygon) > options.planarity_tolerance_m) ++st.non_planar;
  model.polygons.push_back(std::move(polygon));
  ++st.polygons_read;
  return true;
}

}  // namespace georeg::model
