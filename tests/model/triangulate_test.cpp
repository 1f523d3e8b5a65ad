// Triangulation of planar polygons with holes ([P] III-A) and Newell areas.
#include "georeg/model/triangulate.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

#include "georeg/model/polygon_area.h"

namespace georeg::model {
namespace {

using V = Eigen::Vector3d;
using Ring = std::vector<V>;

Polygon make(std::vector<Ring> rings, SurfaceType t = SurfaceType::kWall) {
  Polygon p;
  p.type = t;
  p.rings = std::move(rings);
  return p;
}

double area_of(const std::vector<Triangle>& tris) {
  double a = 0.0;
  for (const auto& t : tris) a += 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
  return a;
}

// Even-odd point-in-polygon in the xy plane.
bool inside_xy(const Ring& ring, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const V& a = ring[i];
    const V& b = ring[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) in = !in;
  }
  return in;
}

Ring rect(double x0, double y0, double x1, double y1, double z = 0.0) {
  return {V(x0, y0, z), V(x1, y0, z), V(x1, y1, z), V(x0, y1, z)};
}

TEST(PolygonArea, NewellOfTiltedRectangleAndHoleOfEitherOrientation) {
  // A 3 x 4 rectangle on a plane tilted by 30 deg about x, far from the origin.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 6, V::UnitX()).toRotationMatrix();
  const V o(356000.0, 5655000.0, 50.0);
  auto place = [&](Ring r) {
    for (auto& v : r) v = o + R * v;
    return r;
  };
  const Ring outer = place(rect(0, 0, 3, 4));
  EXPECT_NEAR(ring_area(outer), 12.0, 1e-9);
  Ring hole = place(rect(1, 1, 2, 2));
  EXPECT_NEAR(polygon_area(make({outer, hole})), 11.0, 1e-7);  // coordinates of 5.6e6 m: 1e-9 m steps
  std::reverse(hole.begin(), hole.end());
  EXPECT_NEAR(polygon_area(make({outer, hole})), 11.0, 1e-7);  // coordinates of 5.6e6 m: 1e-9 m steps
  V n, c;
  ASSERT_TRUE(polygon_plane(make({outer}), &n, &c));
  EXPECT_NEAR(n.dot(R * V::UnitZ()), 1.0, 1e-12);
  EXPECT_NEAR(polygon_planarity_error(make({outer, hole})), 0.0, 1e-6);
}

TEST(PolygonArea, DegenerateRingsHaveNoPlane) {
  EXPECT_EQ(ring_area({V(0, 0, 0), V(1, 0, 0)}), 0.0);
  EXPECT_FALSE(polygon_plane(make({{V(0, 0, 0), V(1, 1, 1), V(2, 2, 2)}}), nullptr, nullptr));
  EXPECT_EQ(polygon_area(Polygon{}), 0.0);
}

TEST(Triangulate, SquareGivesTwoTrianglesOrientedLikeTheRing) {
  TriangulationStats st;
  const Polygon p = make({rect(0, 0, 2, 2, 5.0)}, SurfaceType::kRoof);
  const auto tris = triangulate(p, &st);
  ASSERT_EQ(tris.size(), 2u);
  EXPECT_NEAR(area_of(tris), 4.0, 1e-12);
  for (const auto& t : tris) {
    EXPECT_EQ(t.type, SurfaceType::kRoof);
    EXPECT_GT((t.b - t.a).cross(t.c - t.a).z(), 0.0);  // counter-clockwise ring -> +z normal
    EXPECT_EQ(t.a.z(), 5.0);
  }
  Ring cw = rect(0, 0, 2, 2);
  std::reverse(cw.begin(), cw.end());
  for (const auto& t : triangulate(make({cw}))) EXPECT_LT((t.b - t.a).cross(t.c - t.a).z(), 0.0);
  EXPECT_EQ(st.polygons, 1u);
  EXPECT_EQ(st.triangles, 2u);
  EXPECT_EQ(st.degenerate + st.rejected + st.non_planar, 0u);
}

TEST(Triangulate, HoleIsRespected) {
  const Polygon p = make({rect(0, 0, 10, 10), rect(3, 3, 5, 6)});
  const auto tris = triangulate(p);
  EXPECT_NEAR(area_of(tris), 100.0 - 6.0, 1e-9);
  for (const auto& t : tris) {
    const V c = (t.a + t.b + t.c) / 3.0;
    EXPECT_FALSE(c.x() > 3 && c.x() < 5 && c.y() > 3 && c.y() < 6) << "triangle inside the hole";
  }
}

TEST(Triangulate, NonConvexRingStaysInside) {
  // An L with a notch: a convex-hull triangulation would cover the notch.
  const Ring l = {V(0, 0, 0), V(6, 0, 0), V(6, 2, 0), V(2, 2, 0), V(2, 5, 0), V(0, 5, 0)};
  const auto tris = triangulate(make({l}));
  EXPECT_NEAR(area_of(tris), 6 * 2 + 2 * 3, 1e-9);
  for (const auto& t : tris) {
    const V c = (t.a + t.b + t.c) / 3.0;
    EXPECT_TRUE(inside_xy(l, c.x(), c.y()));
  }
}

TEST(Triangulate, VerticalWallFarFromOriginKeepsMillimetres) {
  const V o(356123.456, 5655789.012, 41.5);
  const Ring wall = {o, o + V(7.321, 0.5, 0), o + V(7.321, 0.5, 9.876), o + V(0, 0, 9.876)};
  const auto tris = triangulate(make({wall}));
  EXPECT_NEAR(area_of(tris), std::hypot(7.321, 0.5) * 9.876, 1e-8);
  // The triangles use the input vertices themselves.
  for (const auto& t : tris)
    for (const V* v : {&t.a, &t.b, &t.c}) {
      bool found = false;
      for (const auto& w : wall) found = found || *v == w;
      EXPECT_TRUE(found);
    }
}

TEST(Triangulate, DegenerateAndSelfIntersectingPolygonsAreSkippedAndCounted) {
  TriangulationStats st;
  EXPECT_TRUE(triangulate(make({{V(0, 0, 0), V(1, 0, 0)}}), &st).empty());                      // 2 vertices
  EXPECT_TRUE(triangulate(make({{V(0, 0, 0), V(1, 1, 0), V(2, 2, 0), V(3, 3, 0)}}), &st).empty());  // collinear
  EXPECT_TRUE(triangulate(make({{V(0, 0, 0), V(0, 0, 0), V(1, 0, 0), V(1, 0, 0)}}), &st).empty());  // repeats
  EXPECT_TRUE(triangulate(make({{V(0, 0, 0), V(NAN, 0, 0), V(1, 1, 0)}}), &st).empty());           // NaN
  EXPECT_TRUE(triangulate(Polygon{}, &st).empty());
  EXPECT_EQ(st.degenerate, 5u);
  // A symmetric bow tie has zero Newell area (its lobes cancel): degenerate.
  EXPECT_TRUE(triangulate(make({{V(0, 0, 0), V(2, 2, 0), V(2, 0, 0), V(0, 2, 0)}}), &st).empty());
  EXPECT_EQ(st.degenerate, 6u);
  // An asymmetric one has a plane, but its edges cross: CGAL rejects it.
  const Ring bow = {V(0, 0, 0), V(3, 3, 0), V(3, 0, 0), V(0, 1, 0)};
  EXPECT_TRUE(triangulate(make({bow}), &st).empty());
  EXPECT_EQ(st.rejected, 1u);
  // A hole crossing the exterior ring, likewise.
  EXPECT_TRUE(triangulate(make({rect(0, 0, 4, 4), rect(2, 2, 6, 3)}), &st).empty());
  EXPECT_EQ(st.rejected, 2u);
  EXPECT_EQ(st.triangles, 0u);
}

TEST(Triangulate, RepeatedAndClosingVerticesAreMerged) {
  Ring r = rect(0, 0, 3, 1);
  r.insert(r.begin() + 1, r[1]);
  r.push_back(r.front());
  TriangulationStats st;
  const auto tris = triangulate(make({r}), &st);
  EXPECT_EQ(tris.size(), 2u);
  EXPECT_NEAR(area_of(tris), 3.0, 1e-12);
  EXPECT_EQ(st.zero_area_triangles_dropped, 0u);
}

TEST(Triangulate, NonPlanarPolygonIsCountedAndStillTriangulated) {
  TriangulationStats st;
  Ring r = rect(0, 0, 4, 4);
  r[2].z() = 0.01;  // 1 cm: within the default 5 cm tolerance
  EXPECT_EQ(triangulate(make({r}), &st).size(), 2u);
  EXPECT_EQ(st.non_planar, 0u);
  r[2].z() = 0.5;
  EXPECT_EQ(triangulate(make({r}), &st).size(), 2u);
  EXPECT_EQ(st.non_planar, 1u);
  TriangulationConfig strict;
  strict.planarity_tolerance_m = 0.001;
  r[2].z() = 0.01;
  triangulate(make({r}), &st, strict);
  EXPECT_EQ(st.non_planar, 2u);
}

// Random star-shaped polygons with a random hole, at random orientations:
// the triangles cover exactly the Newell area, and the batch version keeps order.
TEST(Triangulate, RandomStarPolygonsWithHolesMatchNewellArea) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Polygon> polys;
  for (int k = 0; k < 200; ++k) {
    const int n = 6 + static_cast<int>(u(rng) * 20);  // angular gaps <= 90 deg
    Ring outer, hole;
    for (int i = 0; i < n; ++i) {
      const double phi = 2 * M_PI * (i + 0.5 * u(rng)) / n;
      const double rad = 5.0 + 5.0 * u(rng);
      outer.emplace_back(rad * std::cos(phi), rad * std::sin(phi), 0.0);
    }
    for (int i = 0; i < 6; ++i) {
      const double phi = -2 * M_PI * i / 6;  // clockwise hole
      hole.emplace_back(1.0 + 2.0 * std::cos(phi), 0.5 + 2.0 * std::sin(phi), 0.0);  // within 3.2 < 5 cos 45
    }
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(Eigen::Vector4d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized())
            .toRotationMatrix();
    const V o(2.6e6 * u(rng), 1.2e6 * u(rng), 500 * u(rng));
    for (auto* r : {&outer, &hole})
      for (auto& v : *r) v = o + R * v;
    polys.push_back(make({outer, hole}));
  }
  TriangulationStats st;
  const auto all = triangulate(polys, &st);
  EXPECT_EQ(st.polygons, polys.size());
  EXPECT_EQ(st.degenerate + st.rejected, 0u);
  std::size_t offset = 0;
  for (const auto& p : polys) {
    const auto tris = triangulate(p);
    const double a = polygon_area(p);
    ASSERT_GT(a, 0.0);
    EXPECT_NEAR(area_of(tris), a, 1e-6 * a);
    ASSERT_LE(offset + tris.size(), all.size());
    for (std::size_t i = 0; i < tris.size(); ++i) EXPECT_EQ(all[offset + i].a, tris[i].a);
    offset += tris.size();
  }
  EXPECT_EQ(offset, all.size());
}

}  // namespace
}  // namespace georeg::model
