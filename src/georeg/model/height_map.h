#pragma once
// 2D max-height map of the model ([P] III-A, used by the plausibility score
// of [P] III-D): every cell holds the maximum model height over the cell.
//
// Frame: the map frame (world − origin). Cell (ix, iy) covers
// [x_min + ix·cell, x_min + (ix+1)·cell) × [y_min + iy·cell, y_min + (iy+1)·cell);
// iy grows northwards. Empty cells (no building, no DEM) are NaN.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <utility>
#include <vector>

#include "georeg/model/city_model.h"

namespace georeg::model {

struct Dem;

struct HeightMapConfig {
  /// Cell edge length [m]. [P] does not state one; 0.25 m keeps a LoD2 wall
  /// (±0.5 m accurate) within one or two cells and a 1 km² tile at 64 MB.
  double cell_m = 0.25;
  /// Refuse height maps with more cells than this (4e8 float cells = 1.6 GB,
  /// 25 km^2 at 0.25 m): a larger extent means inputs far apart or a too fine cell.
  double max_cells = 4.0e8;
};

template <class V>
void describe(V& v, HeightMapConfig& c) {
  v.field("cell_m", c.cell_m, "height-map cell size [m] ([P] III-D; 0.25 m default, not given in [P])")
      .range(0.01, 100.0);
  v.field("max_cells", c.max_cells, "refuse height maps with more cells than this (memory guard)").range(1.0, 1e11);
}

class HeightMap {
 public:
  HeightMap() = default;
  /// An empty (all-NaN) map of nx × ny cells with its south-west corner at (x_min, y_min), map frame.
  HeightMap(double x_min, double y_min, double cell_m, int nx, int ny);
  /// A map covering [x_min, x_max] × [y_min, y_max] (map frame): the corner is
  /// snapped down to a multiple of the cell size, the size rounded up. Throws
  /// InputError when it would have more than max_cells cells.
  static HeightMap covering(double x_min, double y_min, double x_max, double y_max, double cell_m,
                            double max_cells = 4.0e8);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cell_size() const { return cell_; }
  double x_min() const { return x_min_; }
  double y_min() const { return y_min_; }
  double x_max() const { return x_min_ + nx_ * cell_; }
  double y_max() const { return y_min_ + ny_ * cell_; }
  bool empty() const { return nx_ == 0 || ny_ == 0; }
  bool in_bounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_; }

  /// Height of a cell [m, map frame]; NaN when empty or out of bounds.
  float height(int ix, int iy) const {
    return in_bounds(ix, iy) ? h_[index(ix, iy)] : std::numeric_limits<float>::quiet_NaN();
  }
  /// Height of the cell containing map-frame (x, y); NaN when empty or outside.
  float height_at(double x, double y) const { return height(cell_x(x), cell_y(y)); }

  /// Map frame → cell (floor; may be out of bounds).
  int cell_x(double x) const { return static_cast<int>(std::floor((x - x_min_) / cell_)); }
  int cell_y(double y) const { return static_cast<int>(std::floor((y - y_min_) / cell_)); }
  /// Cell → map-frame centre.
  double center_x(int ix) const { return x_min_ + (ix + 0.5) * cell_; }
  double center_y(int iy) const { return y_min_ + (iy + 0.5) * cell_; }
  /// World ↔ cell: the same with the map origin (ox, oy) added / removed.
  int world_to_cell_x(double x_world, double origin_x) const { return cell_x(x_world - origin_x); }
  int world_to_cell_y(double y_world, double origin_y) const { return cell_y(y_world - origin_y); }
  double cell_to_world_x(int ix, double origin_x) const { return center_x(ix) + origin_x; }
  double cell_to_world_y(int iy, double origin_y) const { return center_y(iy) + origin_y; }

  /// Raises a cell to at least h (no-op out of bounds or for NaN h).
  void raise(int ix, int iy, float h) {
    if (!in_bounds(ix, iy) || std::isnan(h)) return;
    float& c = h_[index(ix, iy)];
    if (std::isnan(c) || h > c) c = h;
  }

  /// Rasterises a triangle (map frame) conservatively: every cell the
  /// triangle's xy projection touches (edges and vertical walls included) is
  /// raised to the triangle's maximum height over that cell (exact: the
  /// maximum of the clipped polygon's vertices).
  void rasterize(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

  /// Sets every still-empty cell to the DEM height (bilinear at the cell
  /// centre; `origin` = world − map offset); cells where the DEM has no data
  /// stay empty. With `max_with_dem`, cells that already hold a building
  /// height take the maximum of both. Returns the number of cells set.
  std::size_t fill_from_dem(const Dem& dem, const Eigen::Vector3d& origin, bool max_with_dem = true);

  /// Bresenham's line algorithm (Bresenham 1965; [P] III-D ray tracing) over
  /// cells from (ix0, iy0) to (ix1, iy1), both included, in order from the
  /// start. fn(ix, iy) returns true to continue, false to stop; the function
  /// returns false when fn stopped it early. Cells outside the map are visited
  /// too (height() is NaN there): the caller decides.
  template <class F>
  static bool for_each_cell_on_line(int ix0, int iy0, int ix1, int iy1, F&& fn) {
    const int dx = std::abs(ix1 - ix0), sx = ix0 < ix1 ? 1 : -1;
    const int dy = -std::abs(iy1 - iy0), sy = iy0 < iy1 ? 1 : -1;
    int err = dx + dy;
    int x = ix0, y = iy0;
    while (true) {
      if (!fn(x, y)) return false;
      if (x == ix1 && y == iy1) return true;
      const int e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        x += sx;
      }
      if (e2 <= dx) {
        err += dx;
        y += sy;
      }
    }
  }
  /// Same between the cells containing map-frame points (x0, y0) and (x1, y1).
  template <class F>
  bool for_each_cell_on_line(double x0, double y0, double x1, double y1, F&& fn) const {
    return for_each_cell_on_line(cell_x(x0), cell_y(y0), cell_x(x1), cell_y(y1), std::forward<F>(fn));
  }

  /// Raw cells, row-major, row 0 = south (iy = 0).
  const std::vector<float>& data() const { return h_; }
  std::vector<float>& data() { return h_; }
  std::size_t filled_cells() const;
  std::size_t memory_bytes() const { return h_.capacity() * sizeof(float); }

 private:
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
  }
  double x_min_ = 0.0, y_min_ = 0.0, cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<float> h_;
};

}  // namespace georeg::model
