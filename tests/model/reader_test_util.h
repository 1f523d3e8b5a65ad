#pragma once
// Helpers of the reader tests: areas computed independently of the module
// (own Newell implementation), per-type sums, a printed summary.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <iostream>
#include <set>
#include <string>

#include "model/test_files.h"
#include "georeg/model/city_model.h"
#include "georeg/model/triangulate.h"

namespace georeg::model::test {

// Newell's formula about the first vertex; holes subtracted by their
// projection onto the exterior's unit normal.
inline double newell_area(const Polygon& p) {
  auto newell = [&](const std::vector<Eigen::Vector3d>& r) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Eigen::Vector3d a = r[i] - p.rings[0][0], b = r[(i + 1) % r.size()] - p.rings[0][0];
      n += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                           (a.x() - b.x()) * (a.y() + b.y()));
    }
    return n;
  };
  const Eigen::Vector3d n0 = newell(p.rings[0]);
  double a = 0.5 * n0.norm();
  for (std::size_t r = 1; r < p.rings.size(); ++r) a -= 0.5 * std::abs(newell(p.rings[r]).dot(n0.normalized()));
  return a;
}

struct TypeSums {
  std::array<std::size_t, kNumSurfaceTypes> polygons{};
  std::array<double, kNumSurfaceTypes> ring_area{};
  std::array<double, kNumSurfaceTypes> triangle_area{};
  TriangulationStats tri;
};

inline TypeSums sums_of(const CityModel& m) {
  TypeSums s;
  for (const auto& p : m.polygons) {
    const int t = static_cast<int>(p.type);
    ++s.polygons[t];
    s.ring_area[t] += newell_area(p);
  }
  for (const auto& t : triangulate(m.polygons, &s.tri))
    s.triangle_area[static_cast<int>(t.type)] += 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
  return s;
}

// Triangle area per type equals the rings' area within 0.5 %; ids unique.
inline void expect_consistent(const CityModel& m, const TypeSums& s) {
  for (int t = 0; t < kNumSurfaceTypes; ++t)
    EXPECT_NEAR(s.triangle_area[t], s.ring_area[t], 0.005 * s.ring_area[t] + 1e-9)
        << surface_type_name(static_cast<SurfaceType>(t));
  std::set<std::string> ids;
  for (const auto& p : m.polygons) EXPECT_TRUE(ids.insert(p.id).second) << "polygon " << p.id << " twice";
}

inline void print_summary(const std::string& file, const CityModel& m, const TypeSums& s, double seconds) {
  std::cout << "[figures] " << file << ": CRS " << (m.crs.empty() ? "-" : m.crs) << " (from '" << m.crs_source
            << "'), buildings " << m.stats.buildings << ", polygons " << m.polygons.size() << ", parse "
            << seconds << " s\n";
  for (int t = 0; t < kNumSurfaceTypes; ++t)
    if (s.polygons[t] > 0)
      std::cout << "[figures]   " << surface_type_name(static_cast<SurfaceType>(t)) << ": " << s.polygons[t]
                << " polygons, ring area " << s.ring_area[t] << " m2, triangle area " << s.triangle_area[t]
                << " m2\n";
  std::cout << "[figures]   duplicates skipped " << m.stats.duplicates_skipped << ", closure skipped "
            << m.stats.closure_skipped << ", degenerate skipped " << m.stats.degenerate_skipped << ", non-planar "
            << m.stats.non_planar << ", log messages suppressed " << m.stats.log_messages_suppressed
            << "; triangles " << s.tri.triangles << " (rejected " << s.tri.rejected << ", degenerate "
            << s.tri.degenerate << ")\n";
  for (const auto& [k, v] : m.stats.notes) std::cout << "[figures]   note " << k << " = " << v << "\n";
}

}  // namespace georeg::model::test
