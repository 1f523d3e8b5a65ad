#pragma once
// Scan preparation for local maps ([P] III-B): "we filter out clutter and
// retain only ground and building points using semantic segmentation".
//
// Stand-in until the filter module (src/georeg/filter/) lands: keeps points by
// their per-point label. A cloud without labels is kept whole (the geometric
// classifier for unlabelled input belongs to the filter module).
#include <cstdint>
#include <vector>

#include "georeg/sensors/point_cloud.h"

namespace georeg::odometry {

/// mask[i] = 1 when point i is kept: its label is ground or building, or the
/// cloud has no labels at all.
std::vector<std::uint8_t> keep_ground_and_building(const sensors::PointCloud& cloud);

}  // namespace georeg::odometry
