#include "georeg/filter/local_ground.h"

#include <gtest/gtest.h>

namespace georeg::filter {
namespace {

TEST(LocalGround, HeightAboveGroundUnderAnOccludingBox) {
  // Ground z = 0.05 x (a 5 % slope) around a 4 m x 4 m box top at 1.5 m:
  // the ground under the box is seen only around it.
  std::vector<Eigen::Vector3f> pts;
  for (float x = -20; x <= 20; x += 0.2f)
    for (float y = -20; y <= 20; y += 0.2f) {
      const bool under_box = std::abs(x) < 2 && std::abs(y) < 2;
      pts.emplace_back(x, y, under_box ? 0.05f * x + 1.5f : 0.05f * x);
    }
  GeometricConfig c;
  const LocalGround g(pts, std::vector<std::uint8_t>(pts.size(), 1), c);
  // Box top: about 1.5 m above ground (minus the slope allowance over <= 2 m).
  const float h_top = g.height_above(Eigen::Vector3f(0, 0, 1.5f));
  EXPECT_GT(h_top, 1.5f - static_cast<float>(c.ground_max_slope * 2.9));
  EXPECT_LE(h_top, 1.5f + 1e-4f);
  // Ground far from the box: height ~ 0 everywhere along the slope.
  for (float x : {-15.f, -5.f, 5.f, 15.f}) {
    const float h = g.height_above(Eigen::Vector3f(x, 10.f, 0.05f * x));
    EXPECT_GE(h, -0.05f * static_cast<float>(c.ground_cell_m));  // the cell's lowest point may lie downhill
    EXPECT_LT(h, 0.15f) << "x " << x;
  }
  // Outside the grid: +inf.
  EXPECT_TRUE(std::isinf(g.height_above(Eigen::Vector3f(100, 0, 0))));
}

TEST(LocalGround, EmptyInputHasNoGround) {
  const LocalGround g({}, {}, GeometricConfig{});
  EXPECT_TRUE(std::isinf(g.height_above(Eigen::Vector3f::Zero())));
  EXPECT_EQ(g.cells_x(), 0);
}

TEST(LocalGround, FarOutlierCoarsensTheGridInsteadOfExhaustingMemory) {
  std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 1, 0}, {5e5f, 5e5f, 0}};
  const LocalGround g(pts, std::vector<std::uint8_t>(3, 1), GeometricConfig{});
  EXPECT_LE(static_cast<double>(g.cells_x()) * g.cells_y(), double(1 << 24) * 1.01);
  EXPECT_GT(g.cell_m(), 1.0);
}

}  // namespace
}  // namespace georeg::filter
