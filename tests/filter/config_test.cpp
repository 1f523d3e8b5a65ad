#include <gtest/gtest.h>

#include <string>

#include "georeg/common/error.h"
#include "georeg/filter/filter_config.h"
#include "georeg/io/config.h"

namespace georeg::filter {
namespace {

TEST(FilterConfig, YamlRoundTripOfEveryField) {
  FilterConfig c;
  c.mode = FilterMode::kGeometric;
  c.keep_ground = false;
  c.geometric.voxel_size_m = 0.75;
  c.geometric.neighbourhood_voxels = 2;
  c.geometric.min_neighbourhood_points = 9;
  c.geometric.max_thickness_m = 0.11;
  c.geometric.max_thickness_ratio = 0.3;
  c.geometric.min_width_ratio = 0.4;
  c.geometric.ground_cell_m = 2.0;
  c.geometric.ground_height_m = 0.5;
  c.geometric.ground_max_slope = 0.2;
  c.geometric.segment_max_angle_deg = 20;
  c.geometric.segment_max_offset_m = 0.3;
  c.geometric.building_min_top_m = 3.5;
  c.geometric.building_min_extent_m = 5.0;
  c.geometric.building_min_points = 77;
  c.geometric.snap_distance_m = 0.2;
  c.geometric.ground_max_normal_angle_deg = 30;
  const std::string yaml = io::dump_config(c);
  EXPECT_NE(yaml.find("[P] III-B"), std::string::npos) << "doc strings are dumped as comments";
  FilterConfig r;
  io::load_config(io::parse_yaml(yaml, "dump"), r, "dump");
  EXPECT_EQ(r.mode, c.mode);
  EXPECT_EQ(r.keep_ground, c.keep_ground);
  EXPECT_EQ(r.keep_building, c.keep_building);
  const GeometricConfig &a = r.geometric, &b = c.geometric;
  EXPECT_EQ(a.voxel_size_m, b.voxel_size_m);
  EXPECT_EQ(a.neighbourhood_voxels, b.neighbourhood_voxels);
  EXPECT_EQ(a.min_neighbourhood_points, b.min_neighbourhood_points);
  EXPECT_EQ(a.max_thickness_m, b.max_thickness_m);
  EXPECT_EQ(a.max_thickness_ratio, b.max_thickness_ratio);
  EXPECT_EQ(a.min_width_ratio, b.min_width_ratio);
  EXPECT_EQ(a.ground_cell_m, b.ground_cell_m);
  EXPECT_EQ(a.ground_height_m, b.ground_height_m);
  EXPECT_EQ(a.ground_max_slope, b.ground_max_slope);
  EXPECT_EQ(a.segment_max_angle_deg, b.segment_max_angle_deg);
  EXPECT_EQ(a.segment_max_offset_m, b.segment_max_offset_m);
  EXPECT_EQ(a.building_min_top_m, b.building_min_top_m);
  EXPECT_EQ(a.building_min_extent_m, b.building_min_extent_m);
  EXPECT_EQ(a.building_min_points, b.building_min_points);
  EXPECT_EQ(a.snap_distance_m, b.snap_distance_m);
  EXPECT_EQ(a.ground_max_normal_angle_deg, b.ground_max_normal_angle_deg);
}

TEST(FilterConfig, UnknownKeyAndBadModeAreErrors) {
  FilterConfig c;
  EXPECT_THROW(io::load_config(io::parse_yaml("geometric:\n  voxel_size: 1\n", "f.yaml"), c, "f.yaml"), InputError);
  try {
    io::load_config(io::parse_yaml("mode: magic\n", "f.yaml"), c, "f.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("geometric"), std::string::npos) << "lists the names: " << e.what();
  }
  EXPECT_THROW(io::load_config(io::parse_yaml("geometric:\n  voxel_size_m: 0\n", "f.yaml"), c, "f.yaml"), InputError);
}

}  // namespace
}  // namespace georeg::filter
