#include "georeg/georef/plausibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include <tbb/parallel_for.h>

namespace georeg::georef {

namespace {

// Fraction t of the horizontal ray o → p at the projection of a cell centre,
// t(ix, iy) = ((c(ix, iy) - o) · dir) / |dir|^2, linear in the cell indices.
struct RayGeometry {
  Eigen::Vector2d o, dir;  // dir = p_xy - o_xy
  double len2 = 0.0;       // |dir|^2
  double t0 = 0.0, tx = 0.0, ty = 0.0;  // t = t0 + tx ix + ty iy
  RayGeometry(const model::HeightMap& map, const Eigen::Vector2d& o_xy, const Eigen::Vector2d& dir_xy)
      : o(o_xy), dir(dir_xy), len2(dir_xy.squaredNorm()) {
    if (len2 <= 0.0) return;
    const Eigen::Vector2d c0(map.center_x(0), map.center_y(0));
    t0 = (c0 - o).dot(dir) / len2;
    tx = map.cell_size() * dir.x() / len2;
    ty = map.cell_size() * dir.y() / len2;
  }
  double t_of(int ix, int iy) const { return len2 > 0.0 ? t0 + tx * ix + ty * iy : 1.0; }
};

}  // namespace

HeightMapBlocks height_map_blocks(const model::HeightMap& map, int shift) {
  HeightMapBlocks b;
  b.shift = shift;
  const int n = 1 << shift;
  b.nbx = (map.nx() + n - 1) / n;
  b.nby = (map.ny() + n - 1) / n;
  b.max.assign(static_cast<std::size_t>(b.nbx) * static_cast<std::size_t>(b.nby),
               -std::numeric_limits<float>::infinity());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int iy = 0; iy < b.nby * n; ++iy) {
    for (int ix = 0; ix < b.nbx * n; ++ix) {
      float& m = b.max[static_cast<std::size_t>(iy >> shift) * b.nbx + (ix >> shift)];
      const float h = map.height(ix, iy);  // NaN beyond the map: the block is never passed over
      if (std::isnan(h) || std::isnan(m)) m = nan;
      else m = std::max(m, h);
    }
  }
  return b;
}

PointScore score_point(const model::HeightMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& p,
                       const PlausibilityConfig& cfg, const HeightMapBlocks* blocks) {
  PointScore s;
  const double length = (p - o).norm();
  const RayGeometry ray(map, o.head<2>(), (p - o).head<2>());
  const int pix = map.cell_x(p.x()), piy = map.cell_y(p.y());
  if (!map.in_bounds(pix, piy) || std::isnan(map.height(pix, piy)) || length <= 0.0) {
    s.outside_map = true;
    return s;
  }
  // Discretised d_p: p's cell centre projected on the ray.
  const double t_p = std::clamp(ray.t_of(pix, piy), 0.0, 1.0);
  s.d_p = std::max(t_p * length, 0.0);
  // Extend the traversal by theta beyond p (3D distance), so that a model
  // surface just behind the measured point is found.
  const double t_end = 1.0 + cfg.theta_m / length;
  const Eigen::Vector2d end = ray.o + ray.dir * t_end;
  const int oix = map.cell_x(o.x()), oiy = map.cell_y(o.y());
  const int eix = ray.len2 > 0.0 ? map.cell_x(end.x()) : pix;
  const int eiy = ray.len2 > 0.0 ? map.cell_y(end.y()) : piy;

  double t_hit = std::numeric_limits<double>::quiet_NaN();
  double h_pm = -std::numeric_limits<double>::infinity();  // highest model cell within theta of p
  bool left_map = false;
  const bool single_cell = (oix == eix && oiy == eiy);
  const double early_exit_m = std::max(cfg.theta_m, cfg.window_depth_m);
  // Passing over blocks: a block whose highest cell stays below the ray over
  // the whole stretch of the ray that can cross it (±dt_block around the
  // current cell), that holds no empty cell, not p's cell and no cell within
  // theta of d_p, changes nothing: its cells are walked without reading them.
  const int shift = blocks ? blocks->shift : 0;
  const int pbx = pix >> shift, pby = piy >> shift;
  const double dt_block =
      ray.len2 > 0.0 ? std::sqrt(2.0) * double(1 << shift) * map.cell_size() / std::sqrt(ray.len2) : 0.0;
  // A block is tested once, at the first of its cells on the ray: passing over
  // fewer blocks than possible leaves the scores unchanged.
  int tested_bx = std::numeric_limits<int>::min(), tested_by = 0;
  bool skip_block = false;
  model::HeightMap::for_each_cell_on_line(oix, oiy, eix, eiy, [&](int ix, int iy) {
    if (blocks) {
      const int bx = ix >> shift, by = iy >> shift;
      if (bx != tested_bx || by != tested_by) {
        tested_bx = bx;
        tested_by = by;
        skip_block = false;
        if (std::isnan(t_hit) && !single_cell && (bx != pbx || by != pby)) {
          const float bm = blocks->at(bx, by);
          if (!std::isnan(bm)) {
            const double t = ray.t_of(ix, iy);
            const double t0 = t - dt_block, t1 = t + dt_block;
            const double h_r_min = std::min(o.z() + t0 * (p.z() - o.z()), o.z() + t1 * (p.z() - o.z()));
            const bool away = t1 * length < s.d_p - cfg.theta_m || t0 * length > s.d_p + cfg.theta_m;
            skip_block = away && double(bm) <= h_r_min + cfg.intersection_margin_m;
          }
        }
      }
      if (skip_block) return true;
    }
    if (!single_cell && ix == oix && iy == oiy) return true;  // the sensor's own cell
    const float hm = map.height(ix, iy);
    if (std::isnan(hm)) {
      left_map = true;
      return false;
    }
    const double t = single_cell ? 1.0 : ray.t_of(ix, iy);
    const double d = t * length;
    if (std::abs(d - s.d_p) <= cfg.theta_m || (ix == pix && iy == piy)) h_pm = std::max(h_pm, double(hm));
    const double h_r = o.z() + t * (p.z() - o.z());  // ray height, interpolated (extrapolated beyond p)
    if (std::isnan(t_hit) && hm > h_r + cfg.intersection_margin_m) {
      t_hit = std::clamp(t, 0.0, t_end);
      // Intersected well before p: c_ray = d_pm / d_p, no hit, not an interior
      // point, whatever the rest of the ray holds.
      if (s.d_p - t_hit * length > early_exit_m) return false;
    }
    return true;
  });
  if (left_map && std::isnan(t_hit)) {
    s.outside_map = true;
    return s;
  }
  s.d_pm = std::isnan(t_hit) ? s.d_p : t_hit * length;
  const double h_p = p.z();
  const double h_own = map.height(pix, piy);
  // Interior point seen through an opening: inside the model volume, shallow.
  if (h_own > h_p + cfg.epsilon_m && s.d_p - s.d_pm > cfg.theta_m && s.d_p - s.d_pm <= cfg.window_depth_m) {
    s.interior = true;
    return s;
  }
  s.c_ray = s.d_p > 0.0 ? std::min(s.d_pm / s.d_p, 1.0) : 1.0;                    // [P] eq. (1)
  s.c_hit = (h_pm >= h_p - cfg.epsilon_m && std::abs(s.d_pm - s.d_p) < cfg.theta_m)  // [P] eq. (2)
                ? 1.0
                : 0.0;
  s.c_p = cfg.w * s.c_ray + (1.0 - cfg.w) * s.c_hit;  // [P] eq. (3)
  return s;
}

std::vector<Eigen::Vector3f> voxel_filter(const std::vector<Eigen::Vector3f>& points, double voxel_m) {
  struct KeyHash {
    std::size_t operator()(const Eigen::Vector3i& k) const {
      return (std::size_t(k.x()) * 73856093u) ^ (std::size_t(k.y()) * 19349663u) ^
             (std::size_t(k.z()) * 83492791u);
    }
  };
  struct KeyEq {
    bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
  };
  std::unordered_set<Eigen::Vector3i, KeyHash, KeyEq> seen;
  std::vector<Eigen::Vector3f> out;
  const double inv = 1.0 / voxel_m;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3i k((p.cast<double>() * inv).array().floor().cast<int>());
    if (seen.insert(k).second) out.push_back(p);
  }
  return out;
}

std::vector<Eigen::Vector3f> scoring_points(const std::vector<Eigen::Vector3f>& points,
                                            const PlausibilityConfig& cfg) {
  std::vector<Eigen::Vector3f> v = voxel_filter(points, cfg.voxel_m);
  const auto cap = static_cast<std::size_t>(std::max(cfg.max_points_per_scan, 0));
  if (cap == 0 || v.size() <= cap) return v;
  std::vector<Eigen::Vector3f> out;
  out.reserve(cap);
  // Even stride over the scan order (the points keep their spatial spread).
  for (std::size_t k = 0; k < cap; ++k) out.push_back(v[k * v.size() / cap]);
  return out;
}

PlausibilityResult plausibility_score(const model::HeightMap& map, const std::vector<ScanRays>& scans,
                                      const Eigen::Isometry3d& T_map_local,
                                      const PlausibilityConfig& cfg, const HeightMapBlocks* blocks,
                                      std::size_t point_stride) {
  const std::size_t stride = std::max<std::size_t>(point_stride, 1);
  // Per-scan sums on worker threads, added in scan order (deterministic).
  struct ScanSums {
    double c_p = 0.0, c_ray = 0.0, c_hit = 0.0;
    std::size_t n = 0, outside = 0, interior = 0;
  };
  std::vector<ScanSums> sums(scans.size());
  tbb::parallel_for(std::size_t(0), scans.size(), [&](std::size_t k) {
    const ScanRays& scan = scans[k];
    ScanSums& u = sums[k];
    const Eigen::Vector3d o = T_map_local * scan.origin;
    for (std::size_t j = 0; j < scan.points.size(); j += stride) {
      const PointScore s = score_point(map, o, T_map_local * scan.points[j].cast<double>(), cfg, blocks);
      if (s.outside_map) {
        ++u.outside;
        continue;
      }
      if (s.interior) {
        ++u.interior;
        continue;
      }
      u.c_p += s.c_p;
      u.c_ray += s.c_ray;
      u.c_hit += s.c_hit;
      ++u.n;
    }
  });
  PlausibilityResult r;
  double sum_scans = 0.0, sum_ray = 0.0, sum_hit = 0.0;
  for (const ScanSums& u : sums) {
    r.outside += u.outside;
    r.interior += u.interior;
    if (u.n == 0) continue;
    sum_scans += u.c_p / static_cast<double>(u.n);  // [P] eq. (4), inner mean over P
    sum_ray += u.c_ray;
    sum_hit += u.c_hit;
    ++r.scans;
    r.points += u.n;
  }
  if (r.scans > 0) {
    r.s_W = sum_scans / static_cast<double>(r.scans);  // [P] eq. (4), outer mean over W
    r.mean_c_ray = sum_ray / static_cast<double>(r.points);
    r.mean_c_hit = sum_hit / static_cast<double>(r.points);
  }
  return r;
}

}  // namespace georeg::georef
