// Where the auto route flies in a tile larger than a flight: the densest
// buildings, the most sky-blocked street points (route_focus.h).
#include <gtest/gtest.h>

#include <cmath>

#include "georeg/sim/raycaster.h"
#include "georeg/sim/route_focus.h"
#include "sim/sim_test_util.h"

namespace georeg::sim {
namespace {

BuildingInfo focus_box_building(double x0, double y0, double side, double height) {
  BuildingInfo b;
  b.footprint = {{{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}}};
  b.ground_z = 50.0;
  b.top_z = 50.0 + height;
  return b;
}

TEST(RouteFocus, BuildingVolumeIsFootprintTimesHeightWithHolesSubtracted) {
  BuildingInfo b = focus_box_building(0.0, 0.0, 10.0, 6.0);
  EXPECT_NEAR(building_volume(b), 600.0, 1e-9);
  b.footprint.push_back({{2, 2}, {2, 4}, {4, 4}, {4, 2}});  // CW hole of 4 m²
  EXPECT_NEAR(building_volume(b), 576.0, 1e-9);
}

TEST(RouteFocus, DensestAreaHoldsTheLargestBuildingVolume) {
  City city;
  city.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(1000, 2000), Eigen::Vector2d(2000, 3000));
  // Many small low houses in the south-west, fewer tall blocks in the north-east.
  for (int i = 0; i < 6; ++i) city.buildings.push_back(focus_box_building(1100 + 20 * i, 2100, 10, 5));  // 3000 m³
  for (int i = 0; i < 3; ++i) city.buildings.push_back(focus_box_building(1700 + 30 * i, 2800, 20, 25));  // 30000 m³
  const Eigen::AlignedBox2d a = densest_building_area(city, 200.0, 20.0);
  EXPECT_NEAR(a.sizes().x(), 200.0, 1e-9);
  EXPECT_NEAR(a.sizes().y(), 200.0, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(a.contains(Eigen::Vector2d(1710 + 30 * i, 2810))) << i;
  EXPECT_FALSE(a.contains(Eigen::Vector2d(1105, 2105)));
  EXPECT_TRUE(city.bounds.contains(a));
  // Bounds smaller than the square: the bounds themselves.
  EXPECT_TRUE(densest_building_area(city, 1500.0, 20.0).isApprox(city.bounds));
}

/// Two 30 m high blocks (x in [-30, -6] and [6, 30], y in [-20, 20]) with a
/// 12 m street between them, on flat ground of 100 m x 100 m.
World focus_canyon_world() {
  World w;
  w.ground = test::flat_ground(50.0, 1.0);
  w.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(-50, -50), Eigen::Vector2d(50, 50));
  using V = Eigen::Vector3f;
  const auto B = sensors::Label::kBuilding;
  for (const float x0 : {-30.0f, 6.0f}) {
    const float x1 = x0 + 24.0f, y0 = -20.0f, y1 = 20.0f, h = 30.0f;
    w.mesh.add_quad(V(x0, y0, 0), V(x1, y0, 0), V(x1, y0, h), V(x0, y0, h), B);
    w.mesh.add_quad(V(x1, y0, 0), V(x1, y1, 0), V(x1, y1, h), V(x1, y0, h), B);
    w.mesh.add_quad(V(x1, y1, 0), V(x0, y1, 0), V(x0, y1, h), V(x1, y1, h), B);
    w.mesh.add_quad(V(x0, y1, 0), V(x0, y0, 0), V(x0, y0, h), V(x0, y1, h), B);
    w.mesh.add_quad(V(x0, y0, h), V(x1, y0, h), V(x1, y1, h), V(x0, y1, h), B);
  }
  return w;
}

// The canyon search of both canyon tests: 2 m cells, 3 points 12 m apart, over the world's ±48 m.
RouteFocusConfig focus_canyon_config() {
  RouteFocusConfig c;
  c.canyon_cell_m = 2.0;
  c.canyon_points = 3;
  c.canyon_separation_m = 12.0;
  return c;
}
Eigen::AlignedBox2d focus_canyon_area() { return {Eigen::Vector2d(-48, -48), Eigen::Vector2d(48, 48)}; }

TEST(RouteFocus, CanyonPointsLieInTheStreetBetweenTheBlocksMostBlockedFirst) {
  const World w = focus_canyon_world();
  const RayCaster caster(w);
  const RouteFocusConfig c = focus_canyon_config();
  const Eigen::AlignedBox2d area = focus_canyon_area();
  const double clearance = 2.5, height = 10.0;
  const auto pts = canyon_points(caster, area, height, clearance, c, 10.0, 96, 0.15);
  ASSERT_EQ(pts.size(), 3u);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d& p = pts[i].xy_map;
    EXPECT_LE(std::abs(p.x()), 6.0 - clearance) << i;  // in the street, clear of both facades
    EXPECT_LT(std::abs(p.y()), 20.0) << i;             // between the blocks
    EXPECT_GT(pts[i].blocked_fraction, 0.4) << i;      // 30 m facades 6 m away on both sides
    if (i > 0) {
      EXPECT_LE(pts[i].blocked_fraction, pts[i - 1].blocked_fraction) << i;
    }
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((p - pts[j].xy_map).norm(), c.canyon_separation_m) << i;
    // What the GNSS model will see there.
    const Eigen::Vector3d at(p.x(), p.y(), height);
    EXPECT_NEAR(caster.sky_view(at, 10.0, 96).blocked_fraction, pts[i].blocked_fraction, 1e-12);
  }
  // Open ground far from the blocks is not a canyon.
  EXPECT_LT(caster.sky_view(Eigen::Vector3d(40, 40, height), 10.0, 96).blocked_fraction, 0.15);
  // Nothing blocks more than 99 % of the sky: no points, not a silent pick.
  EXPECT_TRUE(canyon_points(caster, area, height, clearance, c, 10.0, 96, 0.99).empty());
}

// A park's tree crowns block the sky too, but give no street canyon: with
// footprints, only points near a building count.
TEST(RouteFocus, CanyonPointsKeepNearTheGivenFootprints) {
  const World w = focus_canyon_world();
  const RayCaster caster(w);
  const RouteFocusConfig c = focus_canyon_config();
  const Eigen::AlignedBox2d area = focus_canyon_area();
  const std::vector<std::vector<Eigen::Vector2d>> left = {{{-30, -20}, {-6, -20}, {-6, 20}, {-30, 20}}};
  EXPECT_DOUBLE_EQ(distance_to_footprints(left, Eigen::Vector2d(-10, 0)), 0.0);  // inside
  EXPECT_NEAR(distance_to_footprints(left, Eigen::Vector2d(0, 0)), 6.0, 1e-12);
  EXPECT_NEAR(distance_to_footprints(left, Eigen::Vector2d(-3, 23)), std::sqrt(18.0), 1e-12);  // the corner
  EXPECT_TRUE(std::isinf(distance_to_footprints({}, Eigen::Vector2d(0, 0))));
  const auto pts = canyon_points(caster, area, 10.0, 2.5, c, 10.0, 96, 0.15, left, 3.0);
  ASSERT_FALSE(pts.empty());
  for (const CanyonPoint& p : pts) EXPECT_LE(distance_to_footprints(left, p.xy_map), 3.0) << p.xy_map.transpose();
  const auto all = canyon_points(caster, area, 10.0, 2.5, c, 10.0, 96, 0.15);
  ASSERT_FALSE(all.empty());
  EXPECT_GT(distance_to_footprints(left, all.front().xy_map), 3.0);  // without: the street's middle
  // The only footprint far from the blocked street: no canyon at all.
  const std::vector<std::vector<Eigen::Vector2d>> far = {{{40, 40}, {45, 40}, {45, 45}, {40, 45}}};
  EXPECT_TRUE(canyon_points(caster, area, 10.0, 2.5, c, 10.0, 96, 0.15, far, 3.0).empty());
}

}  // namespace
}  // namespace georeg::sim
