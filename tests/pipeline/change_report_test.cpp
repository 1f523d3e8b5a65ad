#include "georeg/pipeline/change_report.h"

#include <gtest/gtest.h>

#include <cmath>

namespace georeg::pipeline {
namespace {

/// A 100 m × 100 m model (0.25 m cells, ground at 0) with two buildings:
/// A (x 20-30, y 20-30, 10 m) and B (x 60-70, y 20-30, 8 m).
model::HeightMap change_test_model() {
  model::HeightMap hm(0.0, 0.0, 0.25, 400, 400);
  for (int iy = 0; iy < 400; ++iy)
    for (int ix = 0; ix < 400; ++ix) {
      const double x = hm.center_x(ix), y = hm.center_y(iy);
      float h = 0.0f;
      if (x > 20 && x < 30 && y > 20 && y < 30) h = 10.0f;
      if (x > 60 && x < 70 && y > 20 && y < 30) h = 8.0f;
      hm.raise(ix, iy, h);
    }
  return hm;
}

/// What the LiDAR saw after the model was made: A stands (its real facade
/// 0.5 m outside the LoD2 wall), B is gone (its ground is seen), C (x 40-48,
/// y 60-66, 6 m) is new, a tree (vegetation, 1 in 8 points mislabelled) at
/// (80, 80) and a 1 m car-sized bump are not structure. 0.25 m point spacing, each seen from 60 m above it.
struct ChangeTestMap {
  sensors::PointCloud m;
  std::vector<Eigen::Vector3f> origins;
};
ChangeTestMap change_test_map(float sensor_height = 60.0f) {
  ChangeTestMap out;
  sensors::PointCloud& m = out.m;
  auto add = [&](double x, double y, double z, sensors::Label l) {
    m.xyz.emplace_back(float(x), float(y), float(z));
    m.label.push_back(static_cast<std::uint8_t>(l));
    out.origins.emplace_back(float(x), float(y), sensor_height);
  };
  for (double y = 20.125; y < 30; y += 0.25)
    for (double z = 0.125; z < 10; z += 0.25) add(19.5, y, z, sensors::Label::kBuilding);
  for (double y = 0.125; y < 100; y += 0.25)
    for (double x = 0.125; x < 100; x += 0.25) {
      if (x > 20 && x < 30 && y > 20 && y < 30) {
        add(x, y, 10.1, sensors::Label::kBuilding);
      } else if (x > 40 && x < 48 && y > 60 && y < 66) {
        add(x, y, 6.0, sensors::Label::kUnknown);
      } else if (std::hypot(x - 80, y - 80) < 3) {
        // Canopy in 8 layers; every 8th point mislabelled (the segmentation is not perfect).
        for (int k = 0; k < 8; ++k) {
          const bool wrong = (int(x * 4) + int(y * 4) + k) % 8 == 0;
          add(x, y, 5.0 + 0.5 * k, wrong ? sensors::Label::kOther : sensors::Label::kVegetation);
        }
      } else if (x > 10 && x < 14 && y > 80 && y < 82) {
        add(x, y, 1.0, sensors::Label::kOther);
      } else {
        add(x, y, 0.05, sensors::Label::kGround);
      }
    }
  return out;
}

TEST(ChangeReport, ARemovedBuildingAndANewOneAreTheOnlyRegions) {
  ChangeStats st;
  const ChangeTestMap map = change_test_map();
  const auto regions = find_changes(map.m, map.origins, change_test_model(), ChangeConfig{}, &st);
  ASSERT_EQ(regions.size(), 2u) << st.cells_compared << " compared, " << st.cells_above << " above, "
                                << st.cells_below << " below, " << st.regions_dropped_small << " dropped";
  // B: 10 m × 10 m seen at the ground, 8 m below the model.
  const ChangeRegion& b = regions[0];
  EXPECT_EQ(b.kind, ChangeKind::kBelowModel);
  EXPECT_NEAR(b.area_m2, 100.0, 1e-9);
  EXPECT_NEAR(b.centroid.x(), 65.0, 1e-9);
  EXPECT_NEAR(b.centroid.y(), 25.0, 1e-9);
  EXPECT_NEAR(b.mean_dz_m, -7.95, 1e-5);
  EXPECT_NEAR(b.mean_model_height_m, 8.0, 1e-6);
  // C: 8 m × 6 m standing 6 m above the ground the model has there.
  const ChangeRegion& c = regions[1];
  EXPECT_EQ(c.kind, ChangeKind::kAboveModel);
  EXPECT_NEAR(c.area_m2, 48.0, 1e-9);
  EXPECT_NEAR(c.centroid.x(), 44.0, 1e-9);
  EXPECT_NEAR(c.centroid.y(), 63.0, 1e-9);
  EXPECT_NEAR(c.max_abs_dz_m, 6.0, 1e-5);
  ASSERT_EQ(c.hull.size(), 4u);  // the rectangle's corners
  EXPECT_EQ(st.cells_above, 48u);
  EXPECT_EQ(st.cells_below, 100u);
  EXPECT_GT(st.points_skipped_by_label, 100u);  // the tree
  EXPECT_EQ(st.roof_piercing_rays, 100u * 16u);  // B's ground through B's roof

  // The real facade stands out of A's LoD2 wall: only the wall margin keeps
  // that from being news.
  ChangeConfig no_margin;
  no_margin.wall_margin_m = 0.0;
  EXPECT_EQ(find_changes(map.m, map.origins, change_test_model(), no_margin).size(), 3u);
  // The tree's mislabelled points alone would make it a new structure.
  ChangeConfig any_share;
  any_share.min_structure_share = 0.0;
  EXPECT_EQ(find_changes(map.m, map.origins, change_test_model(), any_share).size(), 3u);
}

TEST(ChangeReport, ARoofNeverSeenFromAboveIsNotMissing) {
  // The same map seen from 5 m above the ground (a flight below the roofs,
  // or through a window): no ray passed through B's roof.
  const ChangeTestMap low = change_test_map(5.0f);
  ChangeStats st;
  const auto regions = find_changes(low.m, low.origins, change_test_model(), ChangeConfig{}, &st);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_EQ(regions[0].kind, ChangeKind::kAboveModel);  // C
  EXPECT_EQ(st.roof_piercing_rays, 0u);
  // Without sensor origins nothing is said about missing structure either.
  const ChangeTestMap high = change_test_map();
  EXPECT_EQ(find_changes(high.m, {}, change_test_model(), ChangeConfig{}).size(), 1u);
}

TEST(ChangeReport, TheTreeCountsWhenLabelsAreNotTrustedAndSmallRegionsAreDropped) {
  ChangeConfig cfg;
  cfg.skip_vegetation_and_movers = false;
  cfg.min_area_m2 = 60.0;  // C (48 m^2) and the tree (~24 m^2) are too small now
  ChangeStats st;
  const ChangeTestMap map = change_test_map();
  const auto regions = find_changes(map.m, map.origins, change_test_model(), cfg, &st);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_EQ(regions[0].kind, ChangeKind::kBelowModel);
  EXPECT_EQ(st.regions_dropped_small, 2u);
  cfg.min_area_m2 = 8.0;
  EXPECT_EQ(find_changes(map.m, map.origins, change_test_model(), cfg).size(), 3u);
}

TEST(ChangeReport, WallCellsAndUnseenOrOutsideCellsSayNothing) {
  // A building whose walls cross the 1 m cells (x, y 20.5-29.5, 10 m) and
  // only street points around it (a canyon flight sees no roof): a cell a
  // wall crosses holds model heights 0 and 10 and a street point at 0; it
  // must not look like a missing building.
  model::HeightMap hm(0.0, 0.0, 0.25, 400, 400);
  for (int iy = 0; iy < 400; ++iy)
    for (int ix = 0; ix < 400; ++ix) {
      const double x = hm.center_x(ix), y = hm.center_y(iy);
      hm.raise(ix, iy, x > 20.5 && x < 29.5 && y > 20.5 && y < 29.5 ? 10.0f : 0.0f);
    }
  sensors::PointCloud m;
  std::vector<Eigen::Vector3f> o;
  for (double y = 15.125; y < 35; y += 0.25)
    for (double x = 15.125; x < 35; x += 0.25)
      if (!(x > 20.5 && x < 29.5 && y > 20.5 && y < 29.5)) {
        m.xyz.emplace_back(float(x), float(y), 0.0f);
        o.emplace_back(float(x), float(y), 40.0f);  // seen from above
      }
  // And points beyond the model's edge (x > 100) high up: no model, no statement.
  for (double y = 50; y < 60; y += 0.25)
    for (double x = 101; x < 110; x += 0.25) {
      m.xyz.emplace_back(float(x), float(y), 30.0f);
      o.emplace_back(float(x), float(y), 80.0f);
    }
  ChangeStats st;
  EXPECT_TRUE(find_changes(m, o, hm, ChangeConfig{}, &st).empty());
  EXPECT_GT(st.cells_compared, 300u);  // the street cells were compared
  EXPECT_EQ(st.cells_below, 0u);
  EXPECT_EQ(st.cells_above, 0u);
  EXPECT_TRUE(find_changes(sensors::PointCloud{}, {}, change_test_model(), ChangeConfig{}).empty());
}

}  // namespace
}  // namespace georeg::pipeline
