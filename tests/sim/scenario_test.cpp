// Scenario presets and YAML: complete round trip, presets as documented,
// unknown keys / out-of-range values / inconsistent fields as InputErrors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "georeg/common/error.h"
#include "georeg/io/config.h"
#include "georeg/sim/scenario.h"

namespace georeg::sim {
namespace {

namespace fs = std::filesystem;

std::string write_yaml(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(GEOREG_BINARY_DIR) / "test_scenario";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(Scenario, EveryPresetRoundTripsThroughItsYamlAndIsInRange) {
  for (const auto& name : scenario_names()) {
    const ScenarioConfig s = scenario_preset(name);
    const std::string yaml = scenario_yaml(s);
    // Loading checks every .range() of every nested config.
    const std::string path = write_yaml(name + ".yaml", yaml);
    ScenarioConfig back;
    ASSERT_NO_THROW(back = load_scenario(path)) << name;
    EXPECT_EQ(scenario_yaml(back), yaml) << name;
    EXPECT_EQ(back.name, name);
    EXPECT_FALSE(s.description.empty()) << name;
  }
}

TEST(Scenario, DumpContainsEverySectionWithComments) {
  const std::string yaml = scenario_yaml(scenario_preset("campus"));
  for (const char* key : {"\ncity:", "\nworld:", "\nflight:", "\nlidar:", "\nimu:", "\nattitude:", "\ngnss:",
                          "\ntruth_model:", "  limits:", "multipath_max_m:", "tree_density_per_ha:",
                          "has_magnetometer:", "gyro_noise_density:", "block_min_m:"})
    EXPECT_NE(yaml.find(key), std::string::npos) << key;
  EXPECT_NE(yaml.find("# "), std::string::npos);
}

TEST(Scenario, PresetsMirrorThePaper) {
  const ScenarioConfig campus = scenario_preset("campus");
  EXPECT_DOUBLE_EQ(campus.flight.duration_s, 166.0);  // [P] 11-17-39
  EXPECT_LE(campus.gnss.multipath_max_m, 4.0);
  const ScenarioConfig canyon = scenario_preset("canyon");
  EXPECT_DOUBLE_EQ(canyon.gnss.multipath_max_m, 16.0);  // [P] III-C
  EXPECT_TRUE(canyon.visit_canyon_streets);
  EXPECT_GT(canyon.city.canyon_streets, 0);
  EXPECT_GT(scenario_preset("outliers").gnss.outlier_share, 0.5);  // [P] 14-18-47
  EXPECT_GE(scenario_preset("outliers").gnss.outlier_min_m, 100.0);
  EXPECT_FALSE(scenario_preset("vegetation").truth_model.citygml);  // ALS roofs only
  EXPECT_TRUE(scenario_preset("vegetation").truth_model.als);
  EXPECT_FALSE(scenario_preset("no-magnetometer").attitude.has_magnetometer);
  EXPECT_DOUBLE_EQ(scenario_preset("long").flight.duration_s, 3600.0);
  const ScenarioConfig ci = scenario_preset("ci");
  EXPECT_LE(ci.flight.duration_s, 60.0);
  EXPECT_EQ(ci.lidar.columns, 512);
  EXPECT_LE(ci.city.size_x_m * ci.city.size_y_m, 300.0 * 300.0);
}

TEST(Scenario, UnknownPresetListsTheNames) {
  try {
    scenario_preset("moon");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("campus"), std::string::npos) << e.what();
  }
}

TEST(Scenario, FileStartsFromItsBaseAndOverrides) {
  const std::string path = write_yaml("base.yaml",
                                      "base: canyon\n"
                                      "name: my-canyon\n"
                                      "flight:\n"
                                      "  duration_s: 30\n"
                                      "gnss:\n"
                                      "  outlier_share: 0.2\n");
  const ScenarioConfig s = load_scenario(path);
  EXPECT_EQ(s.name, "my-canyon");
  EXPECT_EQ(s.base, "canyon");
  EXPECT_DOUBLE_EQ(s.flight.duration_s, 30.0);
  EXPECT_DOUBLE_EQ(s.gnss.outlier_share, 0.2);
  EXPECT_DOUBLE_EQ(s.gnss.multipath_max_m, 16.0);  // from the base
  EXPECT_TRUE(s.visit_canyon_streets);
}

TEST(Scenario, UnknownKeyNamesFileLineAndKey) {
  const std::string path = write_yaml("unknown.yaml", "base: ci\ngnss:\n  rate_hz: 5\n  multipath_maximum: 3\n");
  try {
    load_scenario(path);
    FAIL();
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_EQ(e.source(), path);
    EXPECT_NE(w.find("line 4"), std::string::npos) << w;
    EXPECT_NE(w.find("gnss.multipath_maximum"), std::string::npos) << w;
  }
}

TEST(Scenario, ValueOutOfRangeNamesTheKey) {
  const std::string path = write_yaml("range.yaml", "flight:\n  limits:\n    max_speed_mps: -2\n");
  try {
    load_scenario(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flight.limits.max_speed_mps"), std::string::npos) << e.what();
  }
}

TEST(Scenario, UnknownBaseNamesTheField) {
  const std::string path = write_yaml("badbase.yaml", "base: mars\n");
  try {
    load_scenario(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("base"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mars"), std::string::npos) << e.what();
  }
}

TEST(Scenario, InconsistentFieldsAreRejected) {
  ScenarioConfig s = scenario_preset("ci");
  s.flight.cruise_speed_mps = 8.0;  // above limits.max_speed_mps (6)
  try {
    check_scenario(s, "x.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), InputError::field("flight.cruise_speed_mps"));
  }
  s = scenario_preset("ci");
  s.gnss.outlier_min_m = 900.0;
  EXPECT_THROW(check_scenario(s, "x.yaml"), InputError);
  s = scenario_preset("ci");
  s.city_source = CitySource::kFiles;
  s.city_files = {"/nonexistent/tile.gml"};
  try {
    check_scenario(s, "x.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), InputError::field("city_files[0]"));
  }
}

TEST(Scenario, WaypointsAreConfigurableFromYaml) {
  const std::string path = write_yaml("wp.yaml",
                                      "base: ci\n"
                                      "flight:\n"
                                      "  route: waypoints\n"
                                      "  waypoints:\n"
                                      "    x_m: [10, 50, 90]\n"
                                      "    y_m: [20, 20, 60]\n"
                                      "    hover_s: [0, 4, 0]\n");
  const ScenarioConfig s = load_scenario(path);
  EXPECT_EQ(s.flight.route, RouteMode::kWaypoints);
  ASSERT_EQ(s.flight.waypoints.x_m.size(), 3u);
  EXPECT_DOUBLE_EQ(s.flight.waypoints.hover_s[1], 4.0);
}

}  // namespace
}  // namespace georeg::sim
