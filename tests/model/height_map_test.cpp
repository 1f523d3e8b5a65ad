// 2D max-height map and Bresenham traversal ([P] III-A, III-D).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "georeg/model/dem.h"
#include "georeg/model/height_map.h"

namespace georeg::model {
namespace {

using Cells = std::vector<std::pair<int, int>>;

Cells line_cells(int x0, int y0, int x1, int y1) {
  Cells out;
  HeightMap::for_each_cell_on_line(x0, y0, x1, y1, [&](int x, int y) {
    out.emplace_back(x, y);
    return true;
  });
  return out;
}

/// Maximum height of triangle (a, b, c) over the closed box [x0, x1] × [y0, y1],
/// by enumerating the candidate vertices of their intersection (independent of
/// the clipping in HeightMap::rasterize). NaN when they do not intersect.
double max_over_cell(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double x0,
                     double x1, double y0, double y1) {
  const double eps = 1e-9;
  double best = -std::numeric_limits<double>::infinity();
  const auto in_box = [&](double x, double y) { return x >= x0 - eps && x <= x1 + eps && y >= y0 - eps && y <= y1 + eps; };
  const Eigen::Vector3d v[3] = {a, b, c};
  for (const auto& p : v)
    if (in_box(p.x(), p.y())) best = std::max(best, p.z());
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& p = v[k];
    const Eigen::Vector3d& q = v[(k + 1) % 3];
    for (int axis = 0; axis < 2; ++axis)
      for (double bound : {axis == 0 ? x0 : y0, axis == 0 ? x1 : y1}) {
        const double dp = p[axis] - bound, dq = q[axis] - bound;
        if (dp * dq > 0.0 || dp == dq) continue;
        const Eigen::Vector3d s = p + dp / (dp - dq) * (q - p);
        if (in_box(s.x(), s.y())) best = std::max(best, s.z());
      }
  }
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (std::abs(n.z()) > 1e-12 * n.norm()) {  // non-vertical: corners of the cell under the triangle
    for (double x : {x0, x1})
      for (double y : {y0, y1}) {
        const Eigen::Vector2d p(x, y), a2 = a.head<2>(), b2 = b.head<2>(), c2 = c.head<2>();
        const auto cross2 = [](const Eigen::Vector2d& u, const Eigen::Vector2d& w) { return u.x() * w.y() - u.y() * w.x(); };
        const double d = cross2(b2 - a2, c2 - a2);
        const double l1 = cross2(p - a2, c2 - a2) / d, l2 = cross2(b2 - a2, p - a2) / d;
        if (l1 >= -eps && l2 >= -eps && l1 + l2 <= 1.0 + eps) best = std::max(best, a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z()));
      }
  }
  return std::isinf(best) ? std::numeric_limits<double>::quiet_NaN() : best;
}

TEST(HeightMap, EqualsMaximumModelHeightAtRandomCells) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> xy(0.0, 20.0), z(0.0, 15.0), d(-4.0, 4.0);
  std::vector<std::array<Eigen::Vector3d, 3>> tris;
  for (int i = 0; i < 60; ++i) {
    const Eigen::Vector3d a(xy(rng), xy(rng), z(rng));
    Eigen::Vector3d b = a + Eigen::Vector3d(d(rng), d(rng), d(rng)), c = a + Eigen::Vector3d(d(rng), d(rng), d(rng));
    if (i % 3 == 0) {  // vertical wall triangle: c straight above a point of (a, b)
      const double t = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      c = a + t * (b - a);
      c.z() += 6.0;
    }
    tris.push_back({a, b, c});
  }
  HeightMap map = HeightMap::covering(-5.0, -5.0, 25.0, 25.0, 0.25);
  for (const auto& t : tris) map.rasterize(t[0], t[1], t[2]);

  const auto expected = [&](int ix, int iy) {
    const double x0 = map.x_min() + ix * map.cell_size(), y0 = map.y_min() + iy * map.cell_size();
    double best = std::numeric_limits<double>::quiet_NaN();
    for (const auto& t : tris) {
      const double h = max_over_cell(t[0], t[1], t[2], x0, x0 + map.cell_size(), y0, y0 + map.cell_size());
      if (!std::isnan(h) && (std::isnan(best) || h > best)) best = h;
    }
    return best;
  };
  std::uniform_int_distribution<int> cx(0, map.nx() - 1), cy(0, map.ny() - 1);
  int non_empty = 0;
  for (int k = 0; k < 1500; ++k) {
    int ix = cx(rng), iy = cy(rng);
    if (k % 2 == 0) {  // half of the cells under a random point of a random triangle
      const auto& t = tris[static_cast<std::size_t>(k / 2) % tris.size()];
      std::uniform_real_distribution<double> u(0.0, 1.0);
      double l1 = u(rng), l2 = u(rng);
      if (l1 + l2 > 1.0) l1 = 1.0 - l1, l2 = 1.0 - l2;
      const Eigen::Vector3d p = t[0] + l1 * (t[1] - t[0]) + l2 * (t[2] - t[0]);
      ix = map.cell_x(p.x()), iy = map.cell_y(p.y());
    }
    const double want = expected(ix, iy);
    const float got = map.height(ix, iy);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got)) << ix << "," << iy << " got " << got;
    } else {
      ++non_empty;
      EXPECT_NEAR(got, want, 1e-4) << ix << "," << iy;
    }
  }
  EXPECT_GT(non_empty, 750);
}

TEST(HeightMap, WallOccupiesEveryCellAlongItAtItsTopHeight) {
  HeightMap map = HeightMap::covering(0.0, 0.0, 10.0, 10.0, 0.25);
  const Eigen::Vector3d p(1.1, 1.3, 2.0), q(8.7, 4.9, 2.0);
  const Eigen::Vector3d top = Eigen::Vector3d(0.0, 0.0, 9.5);
  map.rasterize(p, q, q + top);
  map.rasterize(p, q + top, p + top);
  for (int i = 0; i <= 2000; ++i) {
    const Eigen::Vector3d s = p + (q - p) * (i / 2000.0);
    EXPECT_FLOAT_EQ(map.height_at(s.x(), s.y()), 11.5) << s.transpose();
  }
  // Far from the wall nothing is set (no DEM given).
  EXPECT_TRUE(std::isnan(map.height_at(8.0, 1.0)));
  EXPECT_TRUE(std::isnan(map.height_at(1.0, 8.0)));
}

TEST(HeightMap, CellConversionsAndBounds) {
  const HeightMap map = HeightMap::covering(-3.1, 2.2, 7.0, 9.0, 0.5);
  EXPECT_DOUBLE_EQ(map.x_min(), -3.5);
  EXPECT_DOUBLE_EQ(map.y_min(), 2.0);
  EXPECT_GE(map.x_max(), 7.0);
  EXPECT_GE(map.y_max(), 9.0);
  EXPECT_EQ(map.cell_x(-3.5), 0);
  EXPECT_EQ(map.cell_x(-3.01), 0);
  EXPECT_EQ(map.cell_x(-2.99), 1);
  EXPECT_DOUBLE_EQ(map.center_x(0), -3.25);
  EXPECT_DOUBLE_EQ(map.center_y(3), 3.75);
  const double ox = 356000.0, oy = 5655000.0;
  EXPECT_EQ(map.world_to_cell_x(ox + 1.3, ox), map.cell_x(1.3));
  EXPECT_EQ(map.world_to_cell_y(oy + 4.4, oy), map.cell_y(4.4));
  EXPECT_DOUBLE_EQ(map.cell_to_world_x(4, ox), ox + map.center_x(4));
  EXPECT_TRUE(std::isnan(map.height(-1, 0)));
  EXPECT_TRUE(std::isnan(map.height(0, map.ny())));
  EXPECT_TRUE(std::isnan(map.height_at(100.0, 5.0)));
}

TEST(HeightMap, DemFillsCellsWithoutBuildings) {
  Dem dem;
  dem.cols = dem.rows = 12;
  dem.cell_x = dem.cell_y = 1.0;
  dem.x_min = 1000.0;
  dem.y_max = 2012.0;
  dem.z.resize(144);
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) dem.at(c, r) = static_cast<float>(100.0 + 0.1 * dem.center_x(c) - 1000.0 * 0.1);
  dem.at(6, 6) = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3d origin(1000.0, 2000.0, 90.0);
  HeightMap map = HeightMap::covering(0.0, 0.0, 12.0, 12.0, 0.5);
  map.rasterize({2.0, 2.0, 20.0}, {4.0, 2.0, 20.0}, {2.0, 4.0, 20.0});  // a roof triangle at z = 20 (map)
  const std::size_t set = map.fill_from_dem(dem, origin);
  EXPECT_GT(set, 0u);
  // A roof cell keeps the roof height; a ground cell gets the DEM (map frame).
  EXPECT_FLOAT_EQ(map.height_at(2.6, 2.6), 20.0f);
  const double x = 9.1, y = 3.3;
  EXPECT_NEAR(map.height_at(x, y), dem.height_at(map.center_x(map.cell_x(x)) + 1000.0, map.center_y(map.cell_y(y)) + 2000.0) - 90.0, 1e-4);
  // Where the DEM has no data the cell stays empty.
  EXPECT_TRUE(std::isnan(map.height_at(dem.center_x(6) - 1000.0, dem.center_y(6) - 2000.0)));
}

TEST(Bresenham, AxisAlignedLines) {
  EXPECT_EQ(line_cells(0, 0, 4, 0), (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}}));
  EXPECT_EQ(line_cells(2, 5, 2, 1), (Cells{{2, 5}, {2, 4}, {2, 3}, {2, 2}, {2, 1}}));
  EXPECT_EQ(line_cells(-1, 3, -4, 3), (Cells{{-1, 3}, {-2, 3}, {-3, 3}, {-4, 3}}));
  EXPECT_EQ(line_cells(3, 3, 3, 3), (Cells{{3, 3}}));
}

TEST(Bresenham, Diagonals) {
  EXPECT_EQ(line_cells(0, 0, 3, 3), (Cells{{0, 0}, {1, 1}, {2, 2}, {3, 3}}));
  EXPECT_EQ(line_cells(0, 0, -3, 3), (Cells{{0, 0}, {-1, 1}, {-2, 2}, {-3, 3}}));
  EXPECT_EQ(line_cells(2, -1, -1, -4), (Cells{{2, -1}, {1, -2}, {0, -3}, {-1, -4}}));
}

TEST(Bresenham, ShallowSteepAndReversed) {
  // y = 2x/5 rounded: 0, 0, 1, 1, 2, 2 (no ties).
  const Cells shallow{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}};
  EXPECT_EQ(line_cells(0, 0, 5, 2), shallow);
  EXPECT_EQ(line_cells(5, 2, 0, 0), Cells(shallow.rbegin(), shallow.rend()));
  // x = y/5 rounded: 0, 0, 0, 1, 1, 1.
  const Cells steep{{0, 0}, {0, 1}, {0, 2}, {1, 3}, {1, 4}, {1, 5}};
  EXPECT_EQ(line_cells(0, 0, 1, 5), steep);
  EXPECT_EQ(line_cells(1, 5, 0, 0), Cells(steep.rbegin(), steep.rend()));
  // Steep, going down and left: one cell per row.
  EXPECT_EQ(line_cells(0, 0, -2, -7).size(), 8u);
}

TEST(Bresenham, EarlyExit) {
  int visited = 0;
  const bool done = HeightMap::for_each_cell_on_line(0, 0, 10, 3, [&](int, int) { return ++visited < 3; });
  EXPECT_FALSE(done);
  EXPECT_EQ(visited, 3);
  visited = 0;
  EXPECT_TRUE(HeightMap::for_each_cell_on_line(0, 0, 10, 3, [&](int, int) { return ++visited > 0; }));
  EXPECT_EQ(visited, 11);
}

TEST(Bresenham, RandomLinesAreConnectedAndStayOnTheLine) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> u(-40, 40);
  for (int k = 0; k < 500; ++k) {
    const int x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
    const Cells cells = line_cells(x0, y0, x1, y1);
    const int major = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
    ASSERT_EQ(static_cast<int>(cells.size()), major + 1);
    EXPECT_EQ(cells.front(), std::make_pair(x0, y0));
    EXPECT_EQ(cells.back(), std::make_pair(x1, y1));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) {
        EXPECT_LE(std::abs(cells[i].first - cells[i - 1].first), 1);
        EXPECT_LE(std::abs(cells[i].second - cells[i - 1].second), 1);
      }
      // Distance to the ideal line along the minor axis is at most half a cell.
      if (major > 0) {
        const double t = static_cast<double>(i) / major;
        const double ex = x0 + t * (x1 - x0), ey = y0 + t * (y1 - y0);
        EXPECT_LE(std::abs(cells[i].first - ex), 0.5 + 1e-9);
        EXPECT_LE(std::abs(cells[i].second - ey), 0.5 + 1e-9);
      }
    }
  }
}

TEST(Bresenham, MapFrameOverloadUsesTheCellsOfTheEndpoints) {
  const HeightMap map = HeightMap::covering(0.0, 0.0, 10.0, 10.0, 0.5);
  Cells cells;
  map.for_each_cell_on_line(0.2, 0.3, 2.6, 0.4, [&](int x, int y) {
    cells.emplace_back(x, y);
    return true;
  });
  EXPECT_EQ(cells, (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {5, 0}}));
}

}  // namespace
}  // namespace georeg::model
