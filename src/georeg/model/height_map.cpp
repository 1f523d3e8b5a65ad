#include "georeg/model/height_map.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/common/huge_pages.h"
#include "georeg/model/dem.h"

namespace georeg::model {
namespace {

/// A small convex polygon (a triangle clipped by at most four axis-aligned
/// planes has at most 7 vertices).
struct Poly {
  std::array<Eigen::Vector3d, 8> v;
  int n = 0;
};

/// Sutherland–Hodgman against the half-space sign·(p[axis] − bound) ≥ 0
/// (closed: points on the plane are inside). Exact in 3D because the planes
/// are vertical (x = const or y = const).
Poly clip(const Poly& in, int axis, double bound, double sign) {
  Poly out;
  if (in.n == 0) return out;
  for (int k = 0; k < in.n; ++k) {
    const Eigen::Vector3d& p = in.v[static_cast<std::size_t>(k)];
    const Eigen::Vector3d& q = in.v[static_cast<std::size_t>((k + 1) % in.n)];
    const double dp = sign * (p[axis] - bound), dq = sign * (q[axis] - bound);
    if (dp >= 0.0 && out.n < 8) out.v[static_cast<std::size_t>(out.n++)] = p;
    if (((dp > 0.0 && dq < 0.0) || (dp < 0.0 && dq > 0.0)) && out.n < 8) {
      const double t = dp / (dp - dq);
      Eigen::Vector3d x = p + t * (q - p);
      x[axis] = bound;  // exactly on the plane
      out.v[static_cast<std::size_t>(out.n++)] = x;
    }
  }
  return out;
}

}  // namespace

HeightMap::HeightMap(double x_min, double y_min, double cell_m, int nx, int ny)
    : x_min_(x_min), y_min_(y_min), cell_(cell_m), nx_(nx), ny_(ny) {
  if (!(cell_m > 0.0) || nx < 0 || ny < 0) throw std::invalid_argument("HeightMap: cell size must be > 0, sizes >= 0");
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  reserve_huge(h_, n);  // a 1 km² tile at 0.25 m is 64 MiB
  h_.assign(n, std::numeric_limits<float>::quiet_NaN());
}

HeightMap HeightMap::covering(double x_min, double y_min, double x_max, double y_max, double cell_m,
                              double max_cells) {
  if (!(x_max >= x_min && y_max >= y_min)) return HeightMap(0.0, 0.0, cell_m, 0, 0);
  const double x0 = std::floor(x_min / cell_m) * cell_m, y0 = std::floor(y_min / cell_m) * cell_m;
  const double nx = std::max(1.0, std::ceil((x_max - x0) / cell_m));
  const double ny = std::max(1.0, std::ceil((y_max - y0) / cell_m));
  if (!(nx * ny <= max_cells)) {
    // The smallest multiple of the cell size that fits, as a suggestion.
    const double fit = std::ceil(std::sqrt((x_max - x_min) * (y_max - y_min) / max_cells) / cell_m) * cell_m;
    char msg[512];
    std::snprintf(msg, sizeof msg,
                  "the model spans %.2f x %.2f km: %.3g cells of %g m exceed height_map.max_cells = %.3g; inputs far "
                  "apart (mixed CRSs or units?), or use coarser cells, e.g. --set height_map.cell_m=%g",
                  (x_max - x_min) / 1000.0, (y_max - y_min) / 1000.0, nx * ny, cell_m, max_cells, fit);
    throw InputError("height map", "", msg);
  }
  return HeightMap(x0, y0, cell_m, static_cast<int>(nx), static_cast<int>(ny));
}

std::size_t HeightMap::filled_cells() const {
  return static_cast<std::size_t>(std::count_if(h_.begin(), h_.end(), [](float v) { return !std::isnan(v); }));
}

void HeightMap::rasterize(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  if (empty() || !a.allFinite() || !b.allFinite() || !c.allFinite()) return;
  Poly tri;
  tri.v[0] = a, tri.v[1] = b, tri.v[2] = c;
  tri.n = 3;
  const double ymin = std::min({a.y(), b.y(), c.y()}), ymax = std::max({a.y(), b.y(), c.y()});
  // Closed cells: a triangle touching a cell border touches both cells.
  const int iy0 = std::max(0, static_cast<int>(std::ceil((ymin - y_min_) / cell_)) - 1);
  const int iy1 = std::min(ny_ - 1, cell_y(ymax));
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double y0 = y_min_ + iy * cell_, y1 = y0 + cell_;
    const Poly strip = clip(clip(tri, 1, y0, 1.0), 1, y1, -1.0);
    if (strip.n == 0) continue;
    double xmin = strip.v[0].x(), xmax = xmin;
    for (int k = 1; k < strip.n; ++k) {
      xmin = std::min(xmin, strip.v[static_cast<std::size_t>(k)].x());
      xmax = std::max(xmax, strip.v[static_cast<std::size_t>(k)].x());
    }
    const int ix0 = std::max(0, static_cast<int>(std::ceil((xmin - x_min_) / cell_)) - 1);
    const int ix1 = std::min(nx_ - 1, cell_x(xmax));
    for (int ix = ix0; ix <= ix1; ++ix) {
      const double x0 = x_min_ + ix * cell_, x1 = x0 + cell_;
      const Poly piece = clip(clip(strip, 0, x0, 1.0), 0, x1, -1.0);
      if (piece.n == 0) continue;
      double top = piece.v[0].z();
      for (int k = 1; k < piece.n; ++k) top = std::max(top, piece.v[static_cast<std::size_t>(k)].z());
      raise(ix, iy, static_cast<float>(top));  // [P] III-A: cell = maximum height
    }
  }
}

std::size_t HeightMap::fill_from_dem(const Dem& dem, const Eigen::Vector3d& origin, bool max_with_dem) {
  if (empty() || dem.empty()) return 0;
  std::vector<std::size_t> set_per_row(static_cast<std::size_t>(ny_), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, ny_), [&](const tbb::blocked_range<int>& rows) {
    for (int iy = rows.begin(); iy != rows.end(); ++iy) {
      const double y = center_y(iy) + origin.y();
      std::size_t set = 0;
      for (int ix = 0; ix < nx_; ++ix) {
        float& cell = h_[index(ix, iy)];
        if (!std::isnan(cell) && !max_with_dem) continue;
        const double d = dem.height_at(center_x(ix) + origin.x(), y);
        if (std::isnan(d)) continue;
        const float g = static_cast<float>(d - origin.z());
        if (std::isnan(cell) || g > cell) {
          cell = g;
          ++set;
        }
      }
      set_per_row[static_cast<std::size_t>(iy)] = set;
    }
  });
  std::size_t total = 0;
  for (std::size_t s : set_per_row) total += s;
  return total;
}

}  // namespace georeg::model
