#include "georeg/pipeline/change_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace georeg::pipeline {
namespace {

/// What one grid cell knows.
struct ChangeCell {
  float model_min = std::numeric_limits<float>::quiet_NaN(), model_max = model_min;
  float model_near_max = model_min;  ///< highest model point within wall_margin_m
  int points = 0;
  int above = 0;    ///< points above model_near_max + dz
  int pierced = 0;  ///< rays through the model roof to a point dz below it
  int above_skipped = 0;  ///< vegetation / person / vehicle points above model_near_max + dz
  float map_max = -std::numeric_limits<float>::infinity();
  double map_sum = 0.0;
  int flag = -1;  ///< ChangeKind or -1
  double dz = 0.0;
};

/// Andrew's monotone chain; counter-clockwise, no repeated first vertex.
std::vector<Eigen::Vector2d> change_convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

const char* change_kind_name(ChangeKind k) {
  return k == ChangeKind::kAboveModel ? "map_above_model" : "map_below_model";
}

std::vector<ChangeRegion> find_changes(const sensors::PointCloud& map,
                                       const std::vector<Eigen::Vector3f>& origins,
                                       const model::HeightMap& heights, const ChangeConfig& cfg,
                                       ChangeStats* stats) {
  if (!origins.empty() && origins.size() != map.size())
    throw std::invalid_argument("find_changes: one sensor origin per map point expected");
  ChangeStats st;
  std::vector<ChangeRegion> regions;
  if (map.empty() || heights.empty()) {
    if (stats) *stats = st;
    return regions;
  }
  // The grid spans the map's points.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : map.xyz) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p.head<2>().cast<double>());
    hi = hi.cwiseMax(p.head<2>().cast<double>());
  }
  const double c = cfg.cell_m;
  const Eigen::Vector2d origin = (lo / c).array().floor() * c;
  const int nx = int(std::floor((hi.x() - origin.x()) / c)) + 1, ny = int(std::floor((hi.y() - origin.y()) / c)) + 1;
  std::vector<ChangeCell> grid(std::size_t(nx) * std::size_t(ny));
  auto at = [&](int ix, int iy) -> ChangeCell& { return grid[std::size_t(iy) * std::size_t(nx) + std::size_t(ix)]; };

  // Model height range per cell: the height-map cells whose centres lie inside.
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double x0 = origin.x() + ix * c, y0 = origin.y() + iy * c;
      const int hx0 = heights.cell_x(x0 + 0.5 * heights.cell_size()), hx1 = heights.cell_x(x0 + c - 0.5 * heights.cell_size());
      const int hy0 = heights.cell_y(y0 + 0.5 * heights.cell_size()), hy1 = heights.cell_y(y0 + c - 0.5 * heights.cell_size());
      ChangeCell& cell = at(ix, iy);
      bool complete = true;
      float mn = std::numeric_limits<float>::infinity(), mx = -mn;
      for (int hy = hy0; hy <= hy1 && complete; ++hy)
        for (int hx = hx0; hx <= hx1; ++hx) {
          const float h = heights.height(hx, hy);
          if (std::isnan(h)) {
            complete = false;  // partly outside the model: no statement
            break;
          }
          mn = std::min(mn, h);
          mx = std::max(mx, h);
        }
      if (!(complete && mn <= mx)) continue;
      cell.model_min = mn;
      cell.model_max = mx;
      // The highest model point within the wall margin (cells outside the model ignored).
      const double m = cfg.wall_margin_m;
      float near = mx;
      const double e = 0.5 * heights.cell_size();  // height-map cells whose centres lie within
      for (int hy = heights.cell_y(y0 - m + e), hy_end = heights.cell_y(y0 + c + m - e); hy <= hy_end; ++hy)
        for (int hx = heights.cell_x(x0 - m + e), hx_end = heights.cell_x(x0 + c + m - e); hx <= hx_end; ++hx) {
          const float h = heights.height(hx, hy);
          if (h > near) near = h;  // false for NaN
        }
      cell.model_near_max = near;
    }
  const float dz = float(cfg.min_height_change_m);
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3f& p = map.xyz[i];
    if (!p.allFinite()) continue;
    ChangeCell& cell = at(int(std::floor((p.x() - origin.x()) / c)), int(std::floor((p.y() - origin.y()) / c)));
    if (std::isnan(cell.model_max)) continue;
    if (cfg.skip_vegetation_and_movers && map.has_label()) {
      const auto l = static_cast<sensors::Label>(map.label[i]);
      if (l == sensors::Label::kVegetation || l == sensors::Label::kPerson || l == sensors::Label::kVehicle) {
        ++st.points_skipped_by_label;
        if (p.z() > cell.model_near_max + dz) ++cell.above_skipped;
        continue;
      }
    }
    ++cell.points;
    cell.map_sum += p.z();
    cell.map_max = std::max(cell.map_max, p.z());
    if (p.z() > cell.model_near_max + dz) ++cell.above;
    if (origins.empty() || !(p.z() < cell.model_max - dz)) continue;
    // Did the ray from the sensor pass through the model's roof? It crosses
    // the roof height at o + s (p − o); the model must hold the roof there.
    const Eigen::Vector3f& o = origins[i];
    if (!(o.z() > cell.model_max + dz)) continue;
    const float s = (o.z() - cell.model_max) / (o.z() - p.z());
    const Eigen::Vector3f x = o + s * (p - o);
    const float roof = heights.height_at(x.x(), x.y());
    if (roof >= cell.model_max - 0.5f * dz) {
      ++cell.pierced;
      ++st.roof_piercing_rays;
    }
  }
  for (auto& cell : grid) {
    if (cell.points < cfg.min_points) continue;
    ++st.cells_compared;
    // Mostly tree above the model: a few mislabelled leaves are no building.
    const bool structure = double(cell.above) >= cfg.min_structure_share * double(cell.above + cell.above_skipped);
    if (cell.above >= cfg.min_points && structure) {
      cell.flag = int(ChangeKind::kAboveModel);
      cell.dz = cell.map_max - cell.model_max;
      ++st.cells_above;
    } else if (cell.pierced >= cfg.min_points && cell.model_max - cell.model_min < dz &&
               cell.map_max < cell.model_max - dz) {
      cell.flag = int(ChangeKind::kBelowModel);
      cell.dz = cell.map_max - cell.model_max;
      ++st.cells_below;
    }
  }

  // 8-connected regions of one kind.
  std::vector<char> seen(grid.size(), 0);
  std::vector<std::pair<int, int>> stack, members;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const int kind = at(ix, iy).flag;
      if (kind < 0 || seen[std::size_t(iy) * nx + ix]) continue;
      members.clear();
      stack.assign(1, {ix, iy});
      seen[std::size_t(iy) * nx + ix] = 1;
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        members.emplace_back(x, y);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int u = x + dx, v = y + dy;
            if (u < 0 || v < 0 || u >= nx || v >= ny || seen[std::size_t(v) * nx + u] || at(u, v).flag != kind) continue;
            seen[std::size_t(v) * nx + u] = 1;
            stack.emplace_back(u, v);
          }
      }
      ChangeRegion r;
      r.kind = static_cast<ChangeKind>(kind);
      r.cells = members.size();
      r.area_m2 = double(r.cells) * c * c;
      if (r.area_m2 < cfg.min_area_m2) {
        ++st.regions_dropped_small;
        continue;
      }
      std::vector<Eigen::Vector2d> corners;
      for (const auto& [x, y] : members) {
        const ChangeCell& cell = at(x, y);
        const Eigen::Vector2d o = origin + Eigen::Vector2d(x * c, y * c);
        r.centroid += o + Eigen::Vector2d::Constant(0.5 * c);
        r.mean_dz_m += cell.dz;
        r.max_abs_dz_m = std::max(r.max_abs_dz_m, std::abs(cell.dz));
        r.mean_model_height_m += cell.model_max;
        r.mean_map_height_m += cell.map_sum / cell.points;
        for (const Eigen::Vector2d& d : {Eigen::Vector2d(0, 0), Eigen::Vector2d(c, 0), Eigen::Vector2d(0, c), Eigen::Vector2d(c, c)})
          corners.push_back(o + d);
      }
      const double n = double(r.cells);
      r.centroid /= n;
      r.mean_dz_m /= n;
      r.mean_model_height_m /= n;
      r.mean_map_height_m /= n;
      r.hull = change_convex_hull(std::move(corners));
      regions.push_back(std::move(r));
    }
  std::stable_sort(regions.begin(), regions.end(), [](const auto& a, const auto& b) { return a.area_m2 > b.area_m2; });
  if (stats) *stats = st;
  return regions;
}

}  // namespace georeg::pipeline
