#pragma once
// Checks and clean-up of one raw scan before odometry: non-finite points are
// dropped and counted, points closer than min_range_m (the UAV's own frame,
// propellers) or beyond max_range_m are cropped, per-point times that are not
// finite are dropped too. The order of the remaining points is kept.
#include <cstddef>

#include "georeg/sensors/point_cloud.h"

namespace georeg::odometry {

struct ScanPreparationConfig {
  double min_range_m = 1.0;   ///< drop returns closer to the LiDAR than this [m] (UAV frame, propellers)
  double max_range_m = 0.0;   ///< drop returns beyond this [m]; 0 = no limit
};
template <class V>
void describe(V& v, ScanPreparationConfig& c) {
  v.field("min_range_m", c.min_range_m, "drop returns closer to the LiDAR than this [m] (UAV frame, propellers)")
      .range(0.0, 1e4);
  v.field("max_range_m", c.max_range_m, "drop returns beyond this [m]; 0 = no limit").range(0.0, 1e6);
}

struct PreparationStats {
  std::size_t input = 0;          ///< points in the raw scan
  std::size_t non_finite = 0;     ///< NaN / Inf coordinates or time (dropped)
  std::size_t out_of_range = 0;   ///< closer than min_range_m or beyond max_range_m (dropped)
  std::size_t kept = 0;
};

/// Cleans `cloud` (lidar frame) in place; throws std::invalid_argument when
/// its field arrays have inconsistent sizes (PointCloud::check_consistent).
PreparationStats prepare_scan(sensors::PointCloud& cloud, const ScanPreparationConfig& config);

}  // namespace georeg::odometry
