#pragma once
// Height above the local ground: a coarse grid of the lowest point per cell,
// turned into a ground surface that may rise at most `ground_max_slope` per
// metre from any lower point nearby (a cone erosion, two chamfer passes). A
// cell under a car or a tree crown thus takes its height from the visible
// ground around it; a roof seen without its surroundings is its own ground.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "georeg/filter/filter_config.h"

namespace georeg::filter {

class LocalGround {
 public:
  /// Grid over the points with valid[i] != 0 (z is up). No valid point: empty.
  LocalGround(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& valid,
              const GeometricConfig& config);
  /// p.z minus the local ground height under p (>= 0 for the points it was built
  /// from); +inf outside the grid or when it is empty.
  float height_above(const Eigen::Vector3f& p) const;
  /// Local ground height at cell (ix, iy); +inf where no ground is known.
  float ground_at_cell(int ix, int iy) const;
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  double cell_m() const { return cell_; }

 private:
  double cell_ = 1.0;
  double x0_ = 0.0, y0_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<float> ground_;
};

}  // namespace georeg::filter
