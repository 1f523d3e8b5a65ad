#include "georeg/filter/local_ground.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace georeg::filter {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
// A scan or local map spans at most a few km; a grid with more cells than this
// gets coarser cells instead of exhausting memory (e.g. a stray far point).
constexpr double kMaxCells = 1 << 24;
}  // namespace

LocalGround::LocalGround(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& valid,
                         const GeometricConfig& config)
    : cell_(config.ground_cell_m) {
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!valid[i]) continue;
    xmin = std::min<double>(xmin, points[i].x());
    xmax = std::max<double>(xmax, points[i].x());
    ymin = std::min<double>(ymin, points[i].y());
    ymax = std::max<double>(ymax, points[i].y());
  }
  if (!(xmin <= xmax)) return;
  const double area_cells = ((xmax - xmin) / cell_ + 1) * ((ymax - ymin) / cell_ + 1);
  if (area_cells > kMaxCells) cell_ *= std::sqrt(area_cells / kMaxCells);
  x0_ = xmin;
  y0_ = ymin;
  nx_ = static_cast<int>((xmax - xmin) / cell_) + 1;
  ny_ = static_cast<int>((ymax - ymin) / cell_) + 1;
  ground_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), kInf);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!valid[i]) continue;
    const int ix = std::min(nx_ - 1, static_cast<int>((points[i].x() - x0_) / cell_));
    const int iy = std::min(ny_ - 1, static_cast<int>((points[i].y() - y0_) / cell_));
    float& g = ground_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix)];
    g = std::min(g, points[i].z());
  }
  // Cone erosion G(c) = min_c' (lowest(c') + slope * |c - c'|), approximated by
  // a forward and a backward chamfer pass with 8-neighbour weights 1 and sqrt(2).
  const float a = static_cast<float>(config.ground_max_slope * cell_);
  const float b = static_cast<float>(config.ground_max_slope * cell_ * std::numbers::sqrt2);
  auto at = [&](int x, int y) -> float& {
    return ground_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x)];
  };
  for (int y = 0; y < ny_; ++y)
    for (int x = 0; x < nx_; ++x) {
      float g = at(x, y);
      if (x > 0) g = std::min(g, at(x - 1, y) + a);
      if (y > 0) {
        g = std::min(g, at(x, y - 1) + a);
        if (x > 0) g = std::min(g, at(x - 1, y - 1) + b);
        if (x + 1 < nx_) g = std::min(g, at(x + 1, y - 1) + b);
      }
      at(x, y) = g;
    }
  for (int y = ny_ - 1; y >= 0; --y)
    for (int x = nx_ - 1; x >= 0; --x) {
      float g = at(x, y);
      if (x + 1 < nx_) g = std::min(g, at(x + 1, y) + a);
      if (y + 1 < ny_) {
        g = std::min(g, at(x, y + 1) + a);
        if (x + 1 < nx_) g = std::min(g, at(x + 1, y + 1) + b);
        if (x > 0) g = std::min(g, at(x - 1, y + 1) + b);
      }
      at(x, y) = g;
    }
}

float LocalGround::ground_at_cell(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return kInf;
  return ground_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix)];
}

float LocalGround::height_above(const Eigen::Vector3f& p) const {
  if (ground_.empty()) return kInf;
  const double fx = (p.x() - x0_) / cell_, fy = (p.y() - y0_) / cell_;
  if (!(fx >= 0 && fy >= 0 && fx < nx_ && fy < ny_)) return kInf;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  return p.z() - ground_at_cell(ix, iy);  // +inf outside the grid
}

}  // namespace georeg::filter
