// The true world differs from the model as configured.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "georeg/sim/lidar_model.h"
#include "georeg/sim/raycaster.h"
#include "georeg/sim/world.h"
#include "georeg/sim/world_from_model.h"
#include "sim/sim_test_util.h"

namespace georeg::sim {
namespace {

using sensors::Label;

/// Only the facade offsets on: every other deviation and all clutter off.
WorldConfig offsets_only(double lo, double hi) {
  WorldConfig c = world_preset("model");
  c.wall_offset_min_m = lo;
  c.wall_offset_max_m = hi;
  return c;
}

/// Horizontal ray from outside towards the facade of the single test building:
/// distance from the LoD2 wall plane to the true wall (positive: true wall outside).
double measured_offset(const RayCaster& rc, const City& c, const Eigen::Vector2d& dir_in, double z_above_ground) {
  const Eigen::Vector2d ctr = c.bounds.center() - c.origin.head<2>();
  const Eigen::Vector3f o(static_cast<float>(ctr.x() - 30.0 * dir_in.x()), static_cast<float>(ctr.y() - 30.0 * dir_in.y()),
                          static_cast<float>(c.buildings[0].ground_z + z_above_ground - c.origin.z()));
  const RayCaster::Hit h = rc.cast(o, Eigen::Vector3f(dir_in.x(), dir_in.y(), 0.0f), 100.0f);
  EXPECT_TRUE(h.hit);
  EXPECT_EQ(h.label, Label::kBuilding);
  // LoD2 wall: 10 m (x) or 6 m (y) from the centre for the 20 x 12 test building.
  const double lod2 = std::abs(dir_in.x()) > 0.5 ? 10.0 : 6.0;
  return (30.0 - lod2) - h.range;
}

TEST(World, ModelPresetEqualsTheModel) {
  const City c = test::single_building_city(RoofShape::kGabled, 20, 12, 6, 10);
  const World w = build_world(c, world_preset("model"), 1);
  const RayCaster rc(w);
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1)})
    EXPECT_NEAR(measured_offset(rc, c, d, 2.0), 0.0, 1e-4);
  // Ground equals the DEM exactly.
  EXPECT_NEAR(rc.ground_height(5.0, 7.0), 60.0 - c.origin.z(), 1e-5);
  EXPECT_EQ(w.stats.trees + w.stats.people + w.stats.cars + w.stats.windows, 0u);
}

TEST(World, WallOffsetsWithinConfiguredRangeAndCornersClosed) {
  const City c = test::single_building_city(RoofShape::kFlat, 20, 12, 9, 9);
  const World w = build_world(c, offsets_only(0.1, 0.3), 7);
  ASSERT_EQ(w.stats.facade_offsets_m.size(), 4u);
  double mean_abs = 0;
  for (double o : w.stats.facade_offsets_m) {
    EXPECT_GE(std::abs(o), 0.1 - 1e-12);
    EXPECT_LE(std::abs(o), 0.3 + 1e-12);
    mean_abs += std::abs(o) / 4.0;
  }
  EXPECT_GT(mean_abs, 0.1);
  EXPECT_LT(mean_abs, 0.3);
  const RayCaster rc(w);
  // Measured geometrically: each facade moved by one of the drawn offsets (signed, outward > 0).
  std::vector<double> measured;
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(0, -1)}) {
    const double m = measured_offset(rc, c, d, 4.0);
    EXPECT_GE(std::abs(m), 0.1 - 1e-3);
    EXPECT_LE(std::abs(m), 0.3 + 1e-3);
    measured.push_back(m);
  }
  std::vector<double> drawn = w.stats.facade_offsets_m;
  std::sort(drawn.begin(), drawn.end());
  std::sort(measured.begin(), measured.end());
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(measured[i], drawn[i], 1e-3);
  // Closed corners: a ray at the diagonal into the corner region hits the building.
  const Eigen::Vector2d ctr = c.bounds.center() - c.origin.head<2>();
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      const Eigen::Vector3f o(static_cast<float>(ctr.x() + sx * 30.0), static_cast<float>(ctr.y() + sy * 26.0),
                              static_cast<float>(60.0 + 4.0 - c.origin.z()));
      const Eigen::Vector3f tgt(static_cast<float>(ctr.x() + sx * 10.0), static_cast<float>(ctr.y() + sy * 6.0), o.z());
      const RayCaster::Hit h = rc.cast(o, (tgt - o).normalized(), 100.0f);
      EXPECT_TRUE(h.hit && h.label == Label::kBuilding);
      EXPECT_NEAR(h.range, (tgt - o).norm(), 0.6);
    }
}

TEST(World, WindowsLetRaysIntoInteriors) {
  const City c = test::single_building_city(RoofShape::kFlat, 20, 12, 9, 9);
  WorldConfig wc = offsets_only(0.0, 0.0);
  wc.window_probability = 1.0;
  wc.interiors = true;
  const World w = build_world(c, wc, 3);
  EXPECT_GT(w.stats.windows, 10u);
  EXPECT_EQ(w.stats.interior_floors, 2u);  // 3 storeys: 2 floors above the ground slab
  EXPECT_GT(w.stats.partitions, 0u);
  const RayCaster rc(w);
  // A grid of horizontal rays at the south facade: some pass the openings and
  // end inside (beyond the wall), all of those on building surfaces.
  const Eigen::Vector2d ctr = c.bounds.center() - c.origin.head<2>();
  int inside = 0, on_wall = 0;
  for (double x = -9.0; x <= 9.0; x += 0.25)
    for (double z = 0.5; z < 9.0; z += 0.25) {
      const Eigen::Vector3f o(static_cast<float>(ctr.x() + x), static_cast<float>(ctr.y() - 30.0),
                              static_cast<float>(60.0 + z - c.origin.z()));
      const RayCaster::Hit h = rc.cast(o, Eigen::Vector3f::UnitY(), 100.0f);
      ASSERT_TRUE(h.hit);
      EXPECT_EQ(h.label, Label::kBuilding);
      if (h.range > 24.0 + 0.2) ++inside;
      else if (std::abs(h.range - 24.0) < 1e-3) ++on_wall;
    }
  EXPECT_GT(inside, 50);
  EXPECT_GT(on_wall, inside);
}

TEST(World, PitchedRoofsGetOverhangsFlatRoofsParapets) {
  const City gabled = test::single_building_city(RoofShape::kGabled, 20, 12, 6, 10);
  WorldConfig wc = offsets_only(0.0, 0.0);
  wc.overhang_min_m = 0.6;
  wc.overhang_max_m = 0.8;
  const World w = build_world(gabled, wc, 2);
  EXPECT_GT(w.stats.overhang_edges, 0u);
  const RayCaster rc(w);
  const Eigen::Vector2d ctr = gabled.bounds.center() - gabled.origin.head<2>();
  // 0.4 m outside the eave-side wall (y = ±6): a downward ray hits the overhang near eave height.
  for (int s : {-1, 1}) {
    const RayCaster::Hit h = rc.cast(Eigen::Vector3f(static_cast<float>(ctr.x()), static_cast<float>(ctr.y() + s * 6.4), 100.0f),
                                     -Eigen::Vector3f::UnitZ(), 200.0f);
    ASSERT_TRUE(h.hit);
    EXPECT_EQ(h.label, Label::kBuilding);
    const double z = 100.0 - h.range + gabled.origin.z() - 60.0;
    EXPECT_GT(z, 5.0);
    EXPECT_LT(z, 6.0);
  }
  const City flat = test::single_building_city(RoofShape::kFlat, 20, 12, 9, 9);
  WorldConfig wf = offsets_only(0.0, 0.0);
  wf.parapet_probability = 1.0;
  const World wp = build_world(flat, wf, 2);
  EXPECT_EQ(wp.stats.parapets, 1u);
  const RayCaster rp(wp);
  // Just above the roof, a horizontal ray from the centre hits the parapet at the wall.
  const RayCaster::Hit h = rp.cast(Eigen::Vector3f(static_cast<float>(ctr.x()), static_cast<float>(ctr.y()),
                                                   static_cast<float>(69.3 - flat.origin.z())),
                                   Eigen::Vector3f::UnitX(), 50.0f);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range, 10.0, 1e-3);
}

TEST(World, CampusHasClutterAndMovingObjects) {
  CityConfig cc;
  cc.size_x_m = cc.size_y_m = 200.0;
  const City c = generate_city(cc, 8);
  WorldConfig wc;
  wc.ground_cell_m = 1.0;
  const World w = build_world(c, wc, 8);
  EXPECT_GT(w.stats.trees, 10u);
  EXPECT_GT(w.stats.people, 3u);
  EXPECT_GT(w.stats.cars, 5u);
  EXPECT_GT(w.stats.moving_cars, 0u);
  EXPECT_GT(w.stats.poles, 5u);
  EXPECT_GT(w.stats.windows, 100u);
  EXPECT_GT(w.stats.balconies + w.stats.dormers, 0u);
  for (Label l : {Label::kGround, Label::kBuilding, Label::kVegetation, Label::kPerson, Label::kVehicle, Label::kOther})
    EXPECT_GT(w.stats.area_m2[static_cast<std::size_t>(l)], 0.0) << sensors::label_name(l);
  ASSERT_FALSE(w.movers.empty());
  bool moved = false;
  for (std::size_t i = 0; i < w.movers.size(); ++i)
    moved |= (w.mover_pose(i, 0.0).translation() - w.mover_pose(i, 3.0).translation()).norm() > 1.0;
  EXPECT_TRUE(moved);
  // Deterministic.
  const World w2 = build_world(c, wc, 8);
  EXPECT_EQ(w.mesh.vertices, w2.mesh.vertices);
  EXPECT_EQ(w.ground.z, w2.ground.z);
  EXPECT_EQ(w.movers.size(), w2.movers.size());
}

TEST(World, GroundIsRougherThanTheDemWithKerbs) {
  CityConfig cc;
  cc.size_x_m = cc.size_y_m = 200.0;
  const City c = generate_city(cc, 12);
  WorldConfig wc = world_preset("model");
  wc.ground_roughness_m = 0.03;
  wc.dem_error_m = 0.05;
  wc.kerb_height_m = 0.0;
  const World rough = build_world(c, wc, 12);
  double s2 = 0;
  std::size_t n = 0;
  for (int iy = 0; iy < rough.ground.ny; iy += 3)
    for (int ix = 0; ix < rough.ground.nx; ix += 3) {
      const double x = rough.ground.x0 + ix * rough.ground.cell, y = rough.ground.y0 + iy * rough.ground.cell;
      const double d = rough.ground.at(ix, iy) - (c.dem.height_at(x + c.origin.x(), y + c.origin.y()) - c.origin.z());
      s2 += d * d;
      ++n;
    }
  EXPECT_NEAR(std::sqrt(s2 / static_cast<double>(n)), std::hypot(0.03, 0.05), 0.01);
  // Kerbs: the carriageway lies kerb_height below the sidewalk.
  wc.ground_roughness_m = wc.dem_error_m = 0.0;
  wc.kerb_height_m = 0.12;
  const World kerbed = build_world(c, wc, 12);
  // An interior north-south street, beside the middle of a block (not at a crossing).
  const Street& s = c.streets[1];
  ASSERT_DOUBLE_EQ(s.a.x(), s.b.x());
  double y = 0.0;
  bool found = false;
  for (const Block& b : c.blocks)
    if (std::abs(b.box.min().x() - (s.a.x() + 0.5 * s.width_m)) < 1e-6) {
      y = b.box.center().y();
      found = true;
      break;
    }
  ASSERT_TRUE(found);
  const Eigen::Vector2d o2 = c.origin.head<2>();
  const Eigen::Vector2d road = Eigen::Vector2d(s.a.x() + 0.25 * s.width_m, y) - o2;
  const Eigen::Vector2d walk = Eigen::Vector2d(s.a.x() + 0.5 * s.width_m - 0.5 * s.sidewalk_m, y) - o2;
  const double dem_road = c.dem.height_at(road.x() + c.origin.x(), road.y() + c.origin.y()) - c.origin.z();
  const double dem_walk = c.dem.height_at(walk.x() + c.origin.x(), walk.y() + c.origin.y()) - c.origin.z();
  EXPECT_NEAR((kerbed.ground_height(walk.x(), walk.y()) - dem_walk) - (kerbed.ground_height(road.x(), road.y()) - dem_road),
              0.12, 1e-3);
}

TEST(World, RemovedAndAddedBuildings) {
  CityConfig cc;
  cc.size_x_m = cc.size_y_m = 200.0;
  const City c = generate_city(cc, 6);
  WorldConfig wc = world_preset("model");
  wc.removed_buildings = 3;
  wc.added_buildings = 2;
  const World w = build_world(c, wc, 6);
  ASSERT_EQ(w.stats.removed_building_ids.size(), 3u);
  ASSERT_EQ(w.stats.added_building_ids.size(), 2u);
  const RayCaster rc(w);
  auto centre_hit = [&](const std::vector<Eigen::Vector2d>& ring) {
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const auto& p : ring) m += p;
    m = m / static_cast<double>(ring.size()) - c.origin.head<2>();
    return rc.cast(Eigen::Vector3f(static_cast<float>(m.x()), static_cast<float>(m.y()), 500.0f), -Eigen::Vector3f::UnitZ(), 1000.0f);
  };
  for (const auto& id : w.stats.removed_building_ids)
    for (const auto& b : c.buildings)
      if (b.id == id && b.footprint.size() == 1) { EXPECT_EQ(centre_hit(b.footprint[0]).label, Label::kGround) << id; }
  // Added buildings stand where their LoD2 says.
  std::size_t roofs = 0;
  for (const auto& p : w.stats.added_building_lod2) {
    if (p.type != model::SurfaceType::kGround) continue;
    std::vector<Eigen::Vector2d> ring;
    for (const auto& v : p.rings[0]) ring.push_back(v.head<2>());
    const RayCaster::Hit h = centre_hit(ring);
    EXPECT_EQ(h.label, Label::kBuilding);
    roofs += h.label == Label::kBuilding;
  }
  EXPECT_EQ(roofs, 2u);
}

/// Share of vegetation points in one scan from 30 m above the city centre.
double vegetation_share(const std::string& preset, std::uint64_t seed) {
  CityConfig cc = city_preset(preset);
  cc.size_x_m = cc.size_y_m = 160.0;
  const City c = generate_city(cc, seed);
  WorldConfig wc = world_preset(preset);
  wc.ground_cell_m = 1.0;
  const World w = build_world(c, wc, seed);
  const RayCaster rc(w);
  const OusterBeams beams = load_ouster_metadata(test::ouster_json());
  LidarConfig lc;
  lc.columns = 512;
  lc.label_confusion_rate = 0.0;
  const Eigen::Vector2d xy = c.bounds.center() - c.origin.head<2>();
  const auto pose = [&](double) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(xy.x(), xy.y(), rc.surface_height(xy.x(), xy.y()) + 25.0);
    return T;
  };
  ScanStats st;
  simulate_scan(rc, beams, lc, 0.0, pose, seed, &st);
  return static_cast<double>(st.true_label_counts[static_cast<std::size_t>(Label::kVegetation)]) /
         static_cast<double>(st.returns);
}

TEST(World, VegetationSiteHasMoreVegetationThanCampus) {
  const double campus = vegetation_share("campus", 5), veg = vegetation_share("vegetation", 5);
  EXPECT_GT(veg, campus + 0.1);
  EXPECT_GT(veg, 0.25);
  EXPECT_LT(campus, 0.35);
}

TEST(World, FromARealTile) {
  const City c = city_from_model({test::shared("citygml/LoD2_32_324_5729_1_NW.gml")},
                                 {test::shared("dem/3dm_32_324_5729_1_nw_min.asc")});
  WorldConfig wc;
  wc.ground_cell_m = 1.0;
  const World w = build_world(c, wc, 1);
  EXPECT_GT(w.stats.facades, 3u);
  EXPECT_GT(w.stats.area_m2[static_cast<std::size_t>(Label::kBuilding)], 100.0);
  EXPECT_GT(w.stats.trees, 0u);
  const RayCaster rc(w);
  const Eigen::Vector2d m = c.bounds.center() - c.origin.head<2>();
  EXPECT_TRUE(rc.cast(Eigen::Vector3f(static_cast<float>(m.x()), static_cast<float>(m.y()), 500.0f), -Eigen::Vector3f::UnitZ(), 1000.0f).hit);
}

}  // namespace
}  // namespace georeg::sim
