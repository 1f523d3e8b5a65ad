#include "georeg/sim/route_focus.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "georeg/sim/world_detail.h"

namespace georeg::sim {

namespace {

double route_focus_ring_area(const std::vector<Eigen::Vector2d>& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Eigen::Vector2d& p = ring[i];
    const Eigen::Vector2d& q = ring[(i + 1) % ring.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

Eigen::Vector2d route_focus_centre(const BuildingInfo& b) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  if (b.footprint.empty() || b.footprint[0].empty()) return c;
  for (const auto& p : b.footprint[0]) c += p;
  return c / static_cast<double>(b.footprint[0].size());
}

}  // namespace

double building_volume(const BuildingInfo& b) {
  double area = 0.0;
  for (const auto& ring : b.footprint) area += route_focus_ring_area(ring);  // holes are CW: negative
  return std::abs(area) * std::max(0.0, b.top_z - b.ground_z);
}

Eigen::AlignedBox2d densest_building_area(const City& city, double side_m, double step_m) {
  const Eigen::Vector2d lo = city.bounds.min(), hi = city.bounds.max();
  const Eigen::Vector2d size = city.bounds.sizes();
  if (size.x() <= side_m && size.y() <= side_m) return city.bounds;
  std::vector<std::pair<Eigen::Vector2d, double>> mass;
  mass.reserve(city.buildings.size());
  for (const BuildingInfo& b : city.buildings) mass.emplace_back(route_focus_centre(b), building_volume(b));

  // Lower-left corners from lo to hi - side per axis (one position when the
  // bounds are narrower than the square along that axis).
  const auto positions = [&](double a, double b) {
    std::vector<double> out;
    if (b - a <= side_m) {
      out.push_back(0.5 * (a + b) - 0.5 * side_m);
      return out;
    }
    for (double x = a; x <= b - side_m + 1e-9; x += step_m) out.push_back(x);
    if (out.back() < b - side_m) out.push_back(b - side_m);
    return out;
  };
  const std::vector<double> xs = positions(lo.x(), hi.x()), ys = positions(lo.y(), hi.y());
  double best = -1.0;
  Eigen::Vector2d best_lo = lo;
  for (double y : ys)
    for (double x : xs) {
      double v = 0.0;
      for (const auto& [c, vol] : mass)
        if (c.x() >= x && c.x() < x + side_m && c.y() >= y && c.y() < y + side_m) v += vol;
      if (v > best) {
        best = v;
        best_lo = Eigen::Vector2d(x, y);
      }
    }
  return Eigen::AlignedBox2d(best_lo, best_lo + Eigen::Vector2d::Constant(side_m));
}

double distance_to_footprints(const std::vector<std::vector<Eigen::Vector2d>>& rings, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& ring : rings) {
    if (detail::point_in_ring(ring, p)) return 0.0;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const Eigen::Vector2d& a = ring[i];
      const Eigen::Vector2d ab = ring[j] - a;
      const double t = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * ab - p).norm());
    }
  }
  return best;
}

std::vector<CanyonPoint> canyon_points(const RayCaster& caster, const Eigen::AlignedBox2d& area_map,
                                       double height_agl_m, double clearance_m, const RouteFocusConfig& config,
                                       double sky_elevation_mask_deg, int sky_rays, double min_blocked_fraction,
                                       const std::vector<std::vector<Eigen::Vector2d>>& footprints,
                                       double max_building_distance_m) {
  const bool near_buildings = !footprints.empty() && max_building_distance_m > 0.0;
  std::vector<CanyonPoint> candidates;
  const double step = config.canyon_cell_m;
  for (double y = area_map.min().y() + 0.5 * step; y < area_map.max().y(); y += step)
    for (double x = area_map.min().x() + 0.5 * step; x < area_map.max().x(); x += step) {
      const double ground = caster.ground_height(x, y);
      const Eigen::Vector3d p(x, y, ground + height_agl_m);
      // Open to the sky: nothing but low things on the ground below (a street
      // or a yard; not a roof, the inside of a building, a tree crown).
      if (caster.surface_height(x, y) > ground + 0.5 * height_agl_m) continue;
      if (caster.clearance(p, clearance_m) < clearance_m) continue;
      if (near_buildings && distance_to_footprints(footprints, Eigen::Vector2d(x, y)) > max_building_distance_m)
        continue;
      const double blocked = caster.sky_view(p, sky_elevation_mask_deg, sky_rays).blocked_fraction;
      if (blocked > min_blocked_fraction) candidates.push_back({Eigen::Vector2d(x, y), blocked});
    }
  // Most blocked first; ties by position so the choice is deterministic.
  std::sort(candidates.begin(), candidates.end(), [](const CanyonPoint& a, const CanyonPoint& b) {
    if (a.blocked_fraction != b.blocked_fraction) return a.blocked_fraction > b.blocked_fraction;
    if (a.xy_map.y() != b.xy_map.y()) return a.xy_map.y() < b.xy_map.y();
    return a.xy_map.x() < b.xy_map.x();
  });
  std::vector<CanyonPoint> chosen;
  for (const CanyonPoint& c : candidates) {
    if (static_cast<int>(chosen.size()) >= config.canyon_points) break;
    const bool apart = std::all_of(chosen.begin(), chosen.end(), [&](const CanyonPoint& o) {
      return (o.xy_map - c.xy_map).norm() >= config.canyon_separation_m;
    });
    if (apart) chosen.push_back(c);
  }
  return chosen;
}

}  // namespace georeg::sim
