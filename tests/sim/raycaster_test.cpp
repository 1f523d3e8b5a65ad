// Ray caster against analytically known surfaces.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <random>

#include "georeg/sim/raycaster.h"
#include "sim/sim_test_util.h"

namespace georeg::sim {
namespace {

using sensors::Label;

/// Flat ground z = 0 and one wall x = 10 (building), 8 m high.
World wall_world() {
  World w;
  w.ground = test::flat_ground(50.0, 1.0);
  w.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(-50, -50), Eigen::Vector2d(50, 50));
  using V = Eigen::Vector3f;
  w.mesh.add_quad(V(10, -30, -1), V(10, 30, -1), V(10, 30, 8), V(10, -30, 8), Label::kBuilding);
  return w;
}

TEST(RayCaster, HitsAnalyticPlanesWithRangeAndLabel) {
  const World w = wall_world();
  const RayCaster rc(w);
  std::mt19937 gen(3);
  std::normal_distribution<float> nd;
  const std::size_t n = 1000 + 7;  // not a multiple of the packet size
  std::vector<Eigen::Vector3f> o(n, Eigen::Vector3f(0, 0, 1.5f)), d(n);
  for (auto& v : d) v = Eigen::Vector3f(nd(gen), nd(gen), nd(gen)).normalized();
  std::vector<RayCaster::Hit> hits(n);
  rc.cast(o.data(), d.data(), n, 100.0f, hits.data());
  int wall = 0, ground = 0, none = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Expected: nearest of the wall x = 10 (|y| <= 30, z <= 8) and the ground z = 0 (|x|,|y| <= 50).
    double best = 1e9;
    Label lbl = Label::kUnknown;
    if (d[i].x() > 0) {
      const double t = 10.0 / d[i].x();
      const Eigen::Vector3d p = o[i].cast<double>() + t * d[i].cast<double>();
      if (std::abs(p.y()) <= 30 && p.z() <= 8 && t < best) best = t, lbl = Label::kBuilding;
    }
    if (d[i].z() < 0) {
      const double t = 1.5 / -d[i].z();
      const Eigen::Vector3d p = o[i].cast<double>() + t * d[i].cast<double>();
      if (std::abs(p.x()) <= 50 && std::abs(p.y()) <= 50 && t < best) best = t, lbl = Label::kGround;
    }
    if (best > 100.0) {
      EXPECT_FALSE(hits[i].hit) << i;
      ++none;
      continue;
    }
    ASSERT_TRUE(hits[i].hit) << i;
    EXPECT_NEAR(hits[i].range, best, 1e-4 * best + 1e-4) << i;
    EXPECT_EQ(hits[i].label, lbl) << i;
    EXPECT_GE(hits[i].cos_incidence, 0.0f);
    EXPECT_LE(hits[i].cos_incidence, 1.0001f);
    (lbl == Label::kBuilding ? wall : ground)++;
    // Single-ray API agrees with the batch.
    const RayCaster::Hit h1 = rc.cast(o[i], d[i], 100.0f);
    EXPECT_EQ(h1.hit, hits[i].hit);
    EXPECT_NEAR(h1.range, hits[i].range, 1e-5);
  }
  EXPECT_GT(wall, 50);
  EXPECT_GT(ground, 200);
  EXPECT_GT(none, 100);
}

TEST(RayCaster, GroundHeightMatchesTheTriangulatedGrid) {
  World w;
  w.ground = test::flat_ground(20.0, 0.5);
  for (int iy = 0; iy < w.ground.ny; ++iy)
    for (int ix = 0; ix < w.ground.nx; ++ix)
      w.ground.z[static_cast<std::size_t>(iy * w.ground.nx + ix)] =
          static_cast<float>(0.3 * std::sin(0.7 * ix) + 0.2 * std::cos(1.3 * iy) + 0.01 * ix * iy);
  const RayCaster rc(w);
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-19.0, 19.0);
  for (int k = 0; k < 500; ++k) {
    const double x = u(gen), y = u(gen);
    // Heights reach 0.01·80·80 = 64 m in the far corner: cast from 100 m.
    const RayCaster::Hit h = rc.cast(Eigen::Vector3f(x, y, 100.0f), -Eigen::Vector3f::UnitZ(), 200.0f);
    ASSERT_TRUE(h.hit) << x << " " << y;
    EXPECT_NEAR(100.0 - h.range, rc.ground_height(x, y), 3e-4) << x << " " << y;
    EXPECT_EQ(h.label, Label::kGround);
    EXPECT_NEAR(rc.surface_height(x, y, 100.0), rc.ground_height(x, y), 3e-4);
  }
}

TEST(RayCaster, ClearanceIsTheDistanceToTheNearestSurface) {
  const World w = wall_world();
  const RayCaster rc(w);
  EXPECT_NEAR(rc.clearance(Eigen::Vector3d(5, 0, 1.5)), 1.5, 1e-4);   // floor closer than the wall
  EXPECT_NEAR(rc.clearance(Eigen::Vector3d(8, 0, 5)), 2.0, 1e-4);     // wall closer
  EXPECT_NEAR(rc.clearance(Eigen::Vector3d(12, 0, 10)), std::hypot(2.0, 2.0), 1e-4);  // to the wall's top edge
  EXPECT_NEAR(rc.clearance(Eigen::Vector3d(0, 0, 500), 50.0), 50.0, 1e-9);  // capped
}

TEST(RayCaster, SkyBlockedFraction) {
  // Open field: nothing above the horizon mask.
  World open;
  open.ground = test::flat_ground(50.0, 1.0);
  const RayCaster rc_open(open);
  EXPECT_EQ(rc_open.sky_blocked_fraction(Eigen::Vector3d(0, 0, 2)), 0.0);
  // Under a roof: everything blocked.
  World roofed = open;
  using V = Eigen::Vector3f;
  roofed.mesh.add_quad(V(-200, -200, 10), V(200, -200, 10), V(200, 200, 10), V(-200, 200, 10), Label::kBuilding);
  const RayCaster rc_roof(roofed);
  EXPECT_EQ(rc_roof.sky_blocked_fraction(Eigen::Vector3d(0, 0, 2)), 1.0);
  // Beside an infinite-ish wall of height H at distance D: the blocked solid
  // angle share of the cap above elevation e0 is analytic-free but bounded; a
  // taller wall blocks more, and the blocked direction points at the wall.
  World canyon = open;
  canyon.mesh.add_quad(V(10, -500, 0), V(10, 500, 0), V(10, 500, 20), V(10, -500, 20), Label::kBuilding);
  const RayCaster rc_c(canyon);
  const auto view = rc_c.sky_view(Eigen::Vector3d(0, 0, 2), 10.0, 1024);
  // Wall subtends elevations up to atan(18/10) = 61°: about a third of the cap.
  EXPECT_GT(view.blocked_fraction, 0.2);
  EXPECT_LT(view.blocked_fraction, 0.5);
  EXPECT_GT(view.blocked_direction.x(), 0.5);
  EXPECT_GT(rc_c.sky_blocked_fraction(Eigen::Vector3d(5, 0, 2)), view.blocked_fraction);
}

TEST(RayCaster, MovingObjectsFollowSetTime) {
  World w;
  w.ground = test::flat_ground(50.0, 1.0);
  Mesh box;
  using V = Eigen::Vector3f;
  box.add_quad(V(-1, -1, 0), V(1, -1, 0), V(1, -1, 2), V(-1, -1, 2), Label::kVehicle);
  box.add_quad(V(-1, 1, 0), V(1, 1, 0), V(1, 1, 2), V(-1, 1, 2), Label::kVehicle);
  box.add_quad(V(-1, -1, 2), V(1, -1, 2), V(1, 1, 2), V(-1, 1, 2), Label::kVehicle);
  w.prototypes.push_back(box);
  MovingObject m;
  m.prototype = 0;
  m.label = Label::kVehicle;
  m.path = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(40, 0, 0)};
  m.speed_mps = 4.0;
  w.movers.push_back(m);
  RayCaster rc(w);
  const Eigen::Vector3f down = -Eigen::Vector3f::UnitZ();
  rc.set_time(0.0);
  EXPECT_EQ(rc.cast(Eigen::Vector3f(0, 0, 10), down, 50).label, Label::kVehicle);
  EXPECT_NEAR(rc.cast(Eigen::Vector3f(0, 0, 10), down, 50).range, 8.0, 1e-4);
  EXPECT_EQ(rc.cast(Eigen::Vector3f(20, 0, 10), down, 50).label, Label::kGround);
  rc.set_time(5.0);  // 20 m along the path
  EXPECT_EQ(rc.cast(Eigen::Vector3f(0, 0, 10), down, 50).label, Label::kGround);
  EXPECT_EQ(rc.cast(Eigen::Vector3f(20, 0, 10), down, 50).label, Label::kVehicle);
  // Heading along the path: the box's long side faces y; a horizontal ray along -y hits it at y = 1.
  const RayCaster::Hit side = rc.cast(Eigen::Vector3f(20, 10, 1), Eigen::Vector3f(0, -1, 0), 50);
  EXPECT_NEAR(side.range, 9.0, 1e-4);
  rc.set_time(15.0);  // 60 m: back and forth, now at 20 m again heading back
  EXPECT_EQ(rc.cast(Eigen::Vector3f(20, 0, 10), down, 50).label, Label::kVehicle);
  EXPECT_DOUBLE_EQ(rc.time(), 15.0);
}

TEST(RayCaster, ParallelCastsEqualSerialCasts) {
  const World w = wall_world();
  const RayCaster rc(w);
  const std::size_t n = 4096;
  std::vector<Eigen::Vector3f> o(n, Eigen::Vector3f(0, 0, 1.5f)), d(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.01 * static_cast<double>(i), e = -0.5 + 0.8 * std::sin(0.37 * static_cast<double>(i));
    d[i] = Eigen::Vector3f(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
  }
  std::vector<RayCaster::Hit> serial(n), parallel(n);
  rc.cast(o.data(), d.data(), n, 100.0f, serial.data());
  tbb::parallel_for(std::size_t{0}, n / 64, [&](std::size_t k) {
    rc.cast(o.data() + 64 * k, d.data() + 64 * k, 64, 100.0f, parallel.data() + 64 * k);
  });
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(serial[i].hit, parallel[i].hit);
    EXPECT_EQ(serial[i].range, parallel[i].range);
    EXPECT_EQ(serial[i].label, parallel[i].label);
  }
}

}  // namespace
}  // namespace georeg::sim
