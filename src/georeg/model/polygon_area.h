#pragma once
// Area and plane of a polygon with holes (Newell's method).
#include <Eigen/Core>

#include <vector>

#include "georeg/model/city_model.h"

namespace georeg::model {

/// Newell normal of a ring, length = 2 * area (not normalised). Zero for < 3 vertices.
Eigen::Vector3d newell_normal(const std::vector<Eigen::Vector3d>& ring);

/// Area of a ring (Newell), >= 0.
double ring_area(const std::vector<Eigen::Vector3d>& ring);

/// Area of a polygon: exterior ring minus its holes (Newell's formula), >= 0.
double polygon_area(const Polygon& polygon);

/// Best-fit plane of the exterior ring: unit Newell normal n and centroid c.
/// Returns false when the ring is degenerate (normal ~ 0).
bool polygon_plane(const Polygon& polygon, Eigen::Vector3d* n, Eigen::Vector3d* c);

/// Largest distance of any vertex (all rings) to the plane of polygon_plane [m]; 0 if degenerate.
double polygon_planarity_error(const Polygon& polygon);

}  // namespace georeg::model
