// Model sampling ([P] III-A): triangle subdivision to <= 0.1 m^2, vertex
// deduplication, DEM grid samples and footprint masking.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "model/test_files.h"
#include "georeg/common/error.h"
#include "georeg/model/citygml_reader.h"
#include "georeg/model/dem.h"
#include "georeg/model/sampling.h"
#include "georeg/model/triangulate.h"

namespace georeg::model {
namespace {

double area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

using test::kFzk;

TEST(Sampling, EverySubTriangleIsAtMostTheMaximumAreaAndTheyTileTheTriangle) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-15.0, 15.0);
  SamplingConfig cfg;
  for (int k = 0; k < 300; ++k) {
    Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    if (k % 10 == 0) c = a + 0.999 * (b - a) + Eigen::Vector3d(0.0, 0.0, 0.05);  // sliver
    if (k % 10 == 1) b = a + 0.1 * (b - a), c = a + 0.1 * (c - a);             // small
    const int n = subdivision_parts(a, b, c, cfg);
    double sum = 0.0, max_area = 0.0, max_edge = 0.0;
    std::size_t count = 0;
    for_each_subtriangle(a, b, c, n, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
      const double ar = area(p, q, r);
      sum += ar;
      max_area = std::max(max_area, ar);
      max_edge = std::max({max_edge, (q - p).norm(), (r - q).norm(), (p - r).norm()});
      ++count;
    });
    EXPECT_EQ(count, static_cast<std::size_t>(n) * n);
    EXPECT_LE(max_area, cfg.max_triangle_area_m2 * (1.0 + 1e-9)) << "triangle " << k;  // [P] III-A
    EXPECT_LE(max_edge, cfg.max_edge_m * (1.0 + 1e-9));
    EXPECT_NEAR(sum, area(a, b, c), 1e-9 * std::max(1.0, area(a, b, c)));
    // n is minimal: one part fewer would break one of the two limits.
    if (n > 1) {
      const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      EXPECT_TRUE(area(a, b, c) / ((n - 1.0) * (n - 1.0)) > cfg.max_triangle_area_m2 || longest / (n - 1.0) > cfg.max_edge_m);
    }
  }
}

TEST(Sampling, AreaOnlyCriterionAsInThePaper) {
  SamplingConfig cfg;
  cfg.max_edge_m = 0.0;  // [P]: area only
  // A 10 m x 10 m right triangle (50 m^2): n = ceil(sqrt(500)) = 23.
  const Eigen::Vector3d a(0, 0, 0), b(10, 0, 0), c(0, 10, 0);
  EXPECT_EQ(subdivision_parts(a, b, c, cfg), 23);
  EXPECT_EQ(subdivision_parts(a, a + Eigen::Vector3d(0.3, 0, 0), a + Eigen::Vector3d(0, 0.3, 0), cfg), 1);
  EXPECT_THROW(subdivision_parts(a, Eigen::Vector3d(1e7, 0, 0), Eigen::Vector3d(0, 1e7, 0), cfg), InputError);
}

TEST(Sampling, VerticesAreTheLatticeAndSharedEdgesAreDeduplicated) {
  // A 1 m square split into two triangles: same n on both, shared diagonal.
  SamplingConfig cfg;
  const Eigen::Vector3d o(5, 5, 0);
  const Eigen::Vector3d p00 = o, p10 = o + Eigen::Vector3d(1, 0, 0), p11 = o + Eigen::Vector3d(1, 1, 0),
                        p01 = o + Eigen::Vector3d(0, 1, 0);
  std::vector<Triangle> tris = {{p00, p10, p11, SurfaceType::kRoof}, {p00, p11, p01, SurfaceType::kRoof}};
  const int n = subdivision_parts(p00, p10, p11, cfg);
  ASSERT_EQ(n, 3);  // area 0.5 -> ceil(sqrt 5) = 3
  std::vector<Eigen::Vector3d> pts;
  VertexDeduplicator dedup(cfg.dedup_quantum_m);
  SamplingStats st;
  sample_triangles(tris, Eigen::Vector3d(5, 5, 0), cfg, dedup,
                   [&](const Eigen::Vector3d& p, SampleSource s) {
                     EXPECT_EQ(s, SampleSource::kRoof);
                     pts.push_back(p);
                   },
                   &st);
  // The (n+1) x (n+1) lattice of the square, in the map frame (origin removed).
  EXPECT_EQ(pts.size(), 16u);
  EXPECT_EQ(st.duplicates_removed, 2u * 10u - 16u);
  EXPECT_EQ(st.triangle_samples, 16u);
  EXPECT_EQ(st.samples_per_source[static_cast<int>(SampleSource::kRoof)], 16u);
  std::set<std::pair<long, long>> grid;
  for (const auto& p : pts) {
    const double gx = p.x() * 3.0, gy = p.y() * 3.0;
    EXPECT_NEAR(gx, std::round(gx), 1e-9);
    EXPECT_NEAR(gy, std::round(gy), 1e-9);
    EXPECT_NEAR(p.z(), 0.0, 1e-12);
    grid.emplace(std::lround(gx), std::lround(gy));
  }
  EXPECT_EQ(grid.size(), 16u);
}

TEST(Sampling, DeduplicatorQuantises) {
  VertexDeduplicator d(1e-3);
  EXPECT_TRUE(d.insert({1.0, 2.0, 3.0}));
  EXPECT_FALSE(d.insert({1.0002, 2.0001, 2.9998}));
  EXPECT_TRUE(d.insert({1.002, 2.0, 3.0}));
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> u(-100000, 100000);
  std::set<std::tuple<int, int, int>> truth;
  for (int i = 0; i < 20000; ++i) {  // forces several rehashes
    const int x = u(rng), y = u(rng) % 50, z = u(rng) % 7;
    const bool fresh = truth.emplace(x, y, z).second;
    EXPECT_EQ(d.insert(Eigen::Vector3d(x * 1e-3, y * 1e-3, z * 1e-3)), fresh);
  }
  EXPECT_EQ(d.size(), truth.size() + 2);
}

TEST(Sampling, RealModelFzkHausSubTrianglesAndSamplesLieOnTheModel) {
  const CityModel model = read_citygml(kFzk);
  const std::vector<Triangle> tris = triangulate(model.polygons);
  ASSERT_FALSE(tris.empty());
  SamplingConfig cfg;
  const Eigen::Vector3d origin(457800.0, 5439000.0, 100.0);
  double total_area = 0.0;
  for (const Triangle& t : tris) {
    const Eigen::Vector3d a = t.a - origin, b = t.b - origin, c = t.c - origin;
    total_area += area(a, b, c);
    const int n = subdivision_parts(a, b, c, cfg);
    for_each_subtriangle(a, b, c, n, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
      ASSERT_LE(area(p, q, r), 0.1 * (1.0 + 1e-9));  // [P] III-A: every sample triangle <= 0.1 m^2
    });
  }
  std::vector<std::pair<Eigen::Vector3d, SampleSource>> samples;
  VertexDeduplicator dedup;
  SamplingStats st;
  sample_triangles(tris, origin, cfg, dedup, [&](const Eigen::Vector3d& p, SampleSource s) { samples.emplace_back(p, s); }, &st);
  EXPECT_EQ(st.triangles, tris.size());
  // Density: at least one sub-triangle per 0.1 m^2 of surface, and a mesh has
  // at least half as many vertices as triangles (Euler), more where
  // neighbouring triangles were split differently.
  EXPECT_GE(static_cast<double>(st.subtriangles), total_area / 0.1);
  EXPECT_GE(2 * samples.size(), st.subtriangles);
  EXPECT_GT(st.samples_per_source[static_cast<int>(SampleSource::kWall)], 0u);
  EXPECT_GT(st.samples_per_source[static_cast<int>(SampleSource::kRoof)], 0u);
  // Every sample lies on a triangle of its type (distance ~ 0).
  for (std::size_t i = 0; i < samples.size(); i += 7) {
    const auto& [p, s] = samples[i];
    double best = 1e9;
    for (const Triangle& t : tris) {
      if (sample_source(t.type) != s) continue;
      const Eigen::Vector3d a = t.a - origin, b = t.b - origin, c = t.c - origin;
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      const double dist = std::abs(n.dot(p - a));
      // Barycentric inside test on the plane.
      const Eigen::Vector3d q = p - n * n.dot(p - a);
      const double A = (b - a).cross(c - a).dot(n);
      const double l1 = (q - a).cross(c - a).dot(n) / A, l2 = (b - a).cross(q - a).dot(n) / A;
      if (l1 >= -1e-6 && l2 >= -1e-6 && l1 + l2 <= 1.0 + 1e-6) best = std::min(best, dist);
    }
    EXPECT_LT(best, 1e-6) << p.transpose();
  }
}

Dem tilted_dem() {
  Dem d;
  d.source = "tilted";
  d.cols = 10, d.rows = 8;
  d.cell_x = d.cell_y = 1.0;
  d.x_min = 1000.0;
  d.y_max = 2008.0;
  d.z.resize(80);
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) d.at(c, r) = static_cast<float>(60.0 + 0.1 * (d.center_x(c) - 1000.0) + 0.05 * (d.center_y(r) - 2000.0));
  return d;
}

TEST(Sampling, DemGridHasCellsOfAtMostTheConfiguredAreaAndInterpolates) {
  const Dem dem = tilted_dem();
  const Eigen::Vector3d origin(1000.0, 2000.0, 50.0);
  SamplingConfig cfg;
  const DemSampleGrid g = dem_sample_grid(dem, origin, cfg);
  EXPECT_LE(g.dx * g.dy, cfg.dem_cell_area_m2 * (1.0 + 1e-12));
  EXPECT_GT(g.dx * g.dy, 0.8 * cfg.dem_cell_area_m2);
  EXPECT_NEAR(g.nx * g.dx, 10.0, 1e-9);
  EXPECT_NEAR(g.ny * g.dy, 8.0, 1e-9);
  std::size_t n = 0;
  SamplingStats st;
  sample_dem(dem, origin, g, nullptr,
             [&](const Eigen::Vector3d& p, SampleSource s) {
               EXPECT_EQ(s, SampleSource::kTerrain);
               ++n;
               // Inside the outer cell centres the DEM plane is reproduced exactly (map frame).
               if (p.x() > 0.5 && p.x() < 9.5 && p.y() > 0.5 && p.y() < 7.5) {
                 EXPECT_NEAR(p.z(), 60.0 + 0.1 * p.x() + 0.05 * p.y() - 50.0, 1e-4);
               }
             },
             &st);
  EXPECT_EQ(n, static_cast<std::size_t>(g.nx) * g.ny);
  EXPECT_EQ(st.dem_samples, n);
}

TEST(Sampling, DemNoDataGivesNoSamplesAndFootprintsAreDropped) {
  Dem dem = tilted_dem();
  for (int c = 0; c < 3; ++c) dem.at(c, 0) = std::numeric_limits<float>::quiet_NaN();  // NW corner NoData
  const Eigen::Vector3d origin(1000.0, 2000.0, 0.0);
  SamplingConfig cfg;
  const DemSampleGrid g = dem_sample_grid(dem, origin, cfg);
  // A ground polygon 4 x 3 m with a 1 x 1 m courtyard (hole), world coordinates.
  Polygon ground;
  ground.type = SurfaceType::kGround;
  ground.rings.push_back({{1004.0, 2001.0, 60.0}, {1008.0, 2001.0, 60.0}, {1008.0, 2004.0, 60.0}, {1004.0, 2004.0, 60.0}});
  ground.rings.push_back({{1005.0, 2002.0, 60.0}, {1006.0, 2002.0, 60.0}, {1006.0, 2003.0, 60.0}, {1005.0, 2003.0, 60.0}});
  const FootprintMask mask(g, {&ground}, origin);
  // Independent count of grid points inside the ring minus the hole.
  std::size_t inside = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i), y = g.y(j);
      const bool in_outer = x >= 4.0 && x < 8.0 && y >= 1.0 && y < 4.0;
      const bool in_hole = x >= 5.0 && x < 6.0 && y >= 2.0 && y < 3.0;
      EXPECT_EQ(mask.contains(i, j), in_outer && !in_hole) << i << "," << j;
      inside += in_outer && !in_hole;
    }
  EXPECT_EQ(mask.count(), inside);
  EXPECT_NEAR(static_cast<double>(inside) * g.dx * g.dy, 11.0, 1.0);
  SamplingStats st;
  std::size_t n = 0;
  sample_dem(dem, origin, g, &mask,
             [&](const Eigen::Vector3d& p, SampleSource) {
               ++n;
               EXPECT_GT(p.z(), 55.0);  // NoData never becomes 0
               // Half-open rings as in the independent count above.
               const bool in_outer = p.x() >= 4.0 && p.x() < 8.0 && p.y() >= 1.0 && p.y() < 4.0;
               const bool in_hole = p.x() >= 5.0 && p.x() < 6.0 && p.y() >= 2.0 && p.y() < 3.0;
               EXPECT_FALSE(in_outer && !in_hole) << p.transpose();
             },
             &st);
  EXPECT_EQ(st.dem_under_footprint, inside);
  EXPECT_GT(st.dem_nodata, 0u);
  EXPECT_EQ(n + st.dem_under_footprint + st.dem_nodata, static_cast<std::size_t>(g.nx) * g.ny);
  // The NoData cells are 3 x 1 m: about 30 grid points fall in them.
  EXPECT_NEAR(static_cast<double>(st.dem_nodata) * g.dx * g.dy, 3.0, 0.5);
}

}  // namespace
}  // namespace georeg::model
