// ALS roof fallback ([P] III-A): clustering, 2D alpha-shape, vertical wall lines.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "model/test_files.h"
#include "georeg/model/als_roofs.h"
#include "georeg/model/citygml_reader.h"
#include "georeg/model/dem.h"
#include "georeg/model/triangulate.h"

namespace georeg::model {
namespace {

using test::kFzk;

/// Distance from p to a planar polygon (exterior ring only) in 3D.
double distance_to_polygon(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& ring) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < ring.size(); ++i) n += ring[i].cross(ring[(i + 1) % ring.size()]);
  n.normalize();
  const double plane = n.dot(p - ring[0]);
  const Eigen::Vector3d q = p - plane * n;
  // Point in polygon on the two axes the normal is least aligned with.
  int drop = 0;
  n.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const auto& a = ring[i];
    const auto& b = ring[j];
    if ((a[v] > q[v]) != (b[v] > q[v]) && q[u] < (b[u] - a[u]) * (q[v] - a[v]) / (b[v] - a[v]) + a[u]) inside = !inside;
  }
  if (inside) return std::abs(plane);
  double best = 1e300;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Eigen::Vector3d& a = ring[i];
    const Eigen::Vector3d& b = ring[(i + 1) % ring.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (a + t * (b - a))).norm());
  }
  return best;
}

/// ALS-like roof points: uniform on the triangles at `density` pts/m^2 plus Gaussian noise.
std::vector<Eigen::Vector3d> als_points(const std::vector<Triangle>& roofs, const Eigen::Vector3d& origin,
                                        double density, double sigma, std::mt19937& rng) {
  std::vector<Eigen::Vector3d> pts;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma);
  for (const Triangle& t : roofs) {
    const Eigen::Vector3d a = t.a - origin, b = t.b - origin, c = t.c - origin;
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const int n = static_cast<int>(std::lround(area * density));
    for (int i = 0; i < n; ++i) {
      double l1 = u(rng), l2 = u(rng);
      if (l1 + l2 > 1.0) l1 = 1.0 - l1, l2 = 1.0 - l2;
      pts.push_back(a + l1 * (b - a) + l2 * (c - a) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
  }
  return pts;
}

Dem flat_dem(double x0, double y0, double size, double z) {
  Dem d;
  d.cols = d.rows = static_cast<int>(size);
  d.cell_x = d.cell_y = 1.0;
  d.x_min = x0;
  d.y_max = y0 + size;
  d.z.assign(static_cast<std::size_t>(d.cols) * d.rows, static_cast<float>(z));
  return d;
}

TEST(AlsRoofs, FzkHausWallsFromRoofPointsLieOnTheTrueWalls) {
  const CityModel model = read_citygml(kFzk);
  std::vector<Polygon> walls;
  std::vector<Polygon> roof_polys;
  for (const Polygon& p : model.polygons) {
    if (p.type == SurfaceType::kWall) walls.push_back(p);
    if (p.type == SurfaceType::kRoof) roof_polys.push_back(p);
  }
  ASSERT_EQ(walls.size(), 4u);
  const std::vector<Triangle> roof_tris = triangulate(roof_polys);
  const Eigen::Vector3d origin(457800.0, 5439000.0, 100.0);
  for (Polygon& w : walls)
    for (auto& v : w.rings[0]) v -= origin;
  const Dem dem = flat_dem(457800.0, 5439050.0, 100.0, 111.8);  // the FZK-Haus ground height

  for (const double density : {4.0, 10.0}) {
    std::mt19937 rng(static_cast<unsigned>(density * 100));
    const std::vector<Eigen::Vector3d> pts = als_points(roof_tris, origin, density, 0.03, rng);
    AlsConfig cfg;
    AlsStats st;
    const std::vector<AlsRoof> roofs = build_als_roofs(pts, cfg, &st);
    ASSERT_EQ(roofs.size(), 1u) << "density " << density;
    EXPECT_NEAR(roofs[0].area_m2, 120.0, 10.0);  // 12 m x 10 m footprint, slightly inside
    std::vector<Eigen::Vector3d> wall_samples, roof_samples;
    std::vector<Triangle> wall_tris;
    sample_als_walls(roofs, pts, &dem, origin, cfg, std::sqrt(0.1),
                     [&](const Eigen::Vector3d& p, SampleSource s) {
                       (s == SampleSource::kAlsWall ? wall_samples : roof_samples).push_back(p);
                     },
                     &wall_tris, &st);
    EXPECT_EQ(roof_samples.size(), pts.size());
    EXPECT_EQ(st.lines_without_dem, 0u);
    EXPECT_FALSE(wall_tris.empty());
    // Perimeter 44 m, 3.6 to 6.5 m high, samples every 0.316 m: > 1500 samples.
    ASSERT_GT(wall_samples.size(), 1500u);
    std::vector<double> d;
    for (const auto& p : wall_samples) {
      double best = 1e300;
      for (const Polygon& w : walls) best = std::min(best, distance_to_polygon(p, w.rings[0]));
      d.push_back(best);
    }
    std::sort(d.begin(), d.end());
    const double median = d[d.size() / 2], p95 = d[d.size() * 95 / 100];
    RecordProperty("median_m_density_" + std::to_string(static_cast<int>(density)), std::to_string(median));
    RecordProperty("p95_m_density_" + std::to_string(static_cast<int>(density)), std::to_string(p95));
    EXPECT_LT(median, 0.15) << "density " << density;
    EXPECT_LT(p95, 0.3) << "density " << density;  // walls within 0.3 m of the true walls
    // The walls reach the DEM.
    const double lowest = std::min_element(wall_samples.begin(), wall_samples.end(),
                                           [](const auto& a, const auto& b) { return a.z() < b.z(); })->z();
    EXPECT_NEAR(lowest, 111.8 - 100.0, 1e-4);  // the DEM stores float heights

    // Why the outline is moved out by half a point spacing: without it the
    // walls stand inside the house (the outermost ALS points are inside the roof).
    AlsConfig no_offset = cfg;
    no_offset.boundary_offset_spacing = 0.0;
    const auto roofs0 = build_als_roofs(pts, no_offset);
    std::vector<double> d0;
    sample_als_walls(roofs0, pts, &dem, origin, no_offset, std::sqrt(0.1),
                     [&](const Eigen::Vector3d& p, SampleSource s) {
                       if (s != SampleSource::kAlsWall) return;
                       double best = 1e300;
                       for (const Polygon& w : walls) best = std::min(best, distance_to_polygon(p, w.rings[0]));
                       d0.push_back(best);
                     },
                     nullptr);
    std::sort(d0.begin(), d0.end());
    EXPECT_GT(d0[d0.size() * 95 / 100], p95) << "density " << density;
  }
}

TEST(AlsRoofs, ClustersSeparateBuildingsAndDropSmallClusters) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  const auto box = [&](double x0, double y0, double w, double h, double z, int n) {
    for (int i = 0; i < n; ++i) pts.emplace_back(x0 + w * u(rng), y0 + h * u(rng), z);
  };
  box(0.0, 0.0, 10.0, 8.0, 9.0, 500);   // roof A
  box(14.0, 0.0, 6.0, 6.0, 12.0, 250);  // roof B, 4 m away
  box(30.0, 30.0, 0.5, 0.5, 20.0, 5);   // a few stray points
  AlsConfig cfg;
  AlsStats st;
  const auto roofs = build_als_roofs(pts, cfg, &st);
  ASSERT_EQ(roofs.size(), 2u);
  EXPECT_EQ(st.small_clusters, 1u);
  EXPECT_EQ(roofs[0].points + roofs[1].points, 750u);
  const double a0 = roofs[0].points == 500 ? roofs[0].area_m2 : roofs[1].area_m2;
  EXPECT_NEAR(a0, 80.0, 8.0);
  // A courtyard building (ring of roof) keeps its hole: outline edges inside.
  pts.clear();
  for (int i = 0; i < 3000; ++i) {
    const double x = 30.0 * u(rng), y = 30.0 * u(rng);
    if (x > 10.0 && x < 20.0 && y > 10.0 && y < 20.0) continue;
    pts.emplace_back(x, y, 10.0);
  }
  const auto ring = build_als_roofs(pts, cfg);
  ASSERT_EQ(ring.size(), 1u);
  bool inner_edge = false;
  for (const auto& [p, q] : ring[0].outline) {
    const Eigen::Vector2d m = 0.5 * (p.head<2>() + q.head<2>());
    if (m.x() > 9.0 && m.x() < 21.0 && m.y() > 9.0 && m.y() < 21.0) inner_edge = true;
  }
  EXPECT_TRUE(inner_edge);
  EXPECT_NEAR(ring[0].area_m2, 800.0, 40.0);
}

TEST(AlsRoofs, SelectsRoofClassAndSkipsNaN) {
  const Eigen::Vector3d origin(1000.0, 2000.0, 0.0);
  std::vector<Eigen::Vector3d> xyz = {{1001, 2001, 5}, {1002, 2002, 6}, {1003, 2003, 7},
                                      {std::nan(""), 2004, 8}};
  std::vector<std::uint8_t> cls = {6, 2, 6, 6};
  AlsConfig cfg;
  AlsStats st;
  auto roof = select_roof_points(xyz, cls, origin, cfg, &st);
  ASSERT_EQ(roof.size(), 2u);
  EXPECT_EQ(roof[0], Eigen::Vector3d(1, 1, 5));
  EXPECT_EQ(st.non_finite, 1u);
  EXPECT_EQ(st.points_read, 4u);
  cfg.roof_classes = {2};
  EXPECT_EQ(select_roof_points(xyz, cls, origin, cfg).size(), 1u);
}

TEST(AlsRoofs, NoDemMeansNoWallsButRoofPoints) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 400; ++i) pts.emplace_back(8.0 * u(rng), 8.0 * u(rng), 10.0);
  AlsConfig cfg;
  AlsStats st;
  const auto roofs = build_als_roofs(pts, cfg, &st);
  std::size_t walls = 0, roof_pts = 0;
  sample_als_walls(roofs, pts, nullptr, Eigen::Vector3d::Zero(), cfg, 0.3,
                   [&](const Eigen::Vector3d&, SampleSource s) { (s == SampleSource::kAlsWall ? walls : roof_pts)++; },
                   nullptr, &st);
  EXPECT_EQ(walls, 0u);
  EXPECT_EQ(roof_pts, 400u);
  EXPECT_EQ(st.lines_without_dem, st.wall_lines);
  EXPECT_GT(st.wall_lines, 0u);
}

}  // namespace
}  // namespace georeg::model
