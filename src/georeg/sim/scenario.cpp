#include "georeg/sim/scenario.h"

#include <filesystem>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/io/config.h"

namespace georeg::sim {

std::vector<std::string> scenario_names() {
  return {"campus", "canyon", "outliers", "vegetation", "no-magnetometer", "long", "ci"};
}

namespace {

// [P] sequence 11-17-39: 166 s over the Poppelsdorf campus, raw GNSS RMSE
// 0.81 m; mixed buildings; mild 1-4 m errors near facades.
ScenarioConfig campus() {
  ScenarioConfig s;
  s.name = "campus";
  s.description =
      "mild campus flight like [P] 11-17-39 (166 s, raw GNSS errors 1-4 m), synthetic Bonn-Poppelsdorf-like "
      "quarter of mixed buildings; also flies the real NRW tile with --city";
  s.city = city_preset("campus");
  s.world = world_preset("campus");
  s.flight.duration_s = 166.0;
  s.flight.height_agl_m = 12.0;
  s.flight.height_variation_m = 4.0;
  s.flight.cruise_speed_mps = 3.0;
  s.gnss.bias_horizontal_sigma_m = 0.8;
  s.gnss.bias_vertical_sigma_m = 1.5;
  s.gnss.multipath_max_m = 4.0;
  s.gnss.outlier_share = 0.0;
  s.gnss.dropout_share = 0.01;
  return s;
}

// Street canyons: [P] III-C saw horizontal offsets of up to 16 m.
ScenarioConfig canyon() {
  ScenarioConfig s = campus();
  s.name = "canyon";
  s.description =
      "street-canyon flight below the roofs of tall closed blocks, GNSS multipath offsets up to 16 m ([P] III-C); "
      "synthetic dense city with canyon streets; also flies the real NRW tile with --city";
  s.city = city_preset("canyon");
  s.world = world_preset("canyon");
  // Between the 18-40 m facades of a 12 m canyon with 1.3 m balconies on both
  // sides and street lamps (6-8 m, arms over the road): above the lamps plus
  // min_clearance_m, and a small corner-cut margin so the street stays open to
  // the planner (with 2 m the canyons were unreachable and the route skipped them).
  s.flight.height_agl_m = 12.0;
  s.flight.height_variation_m = 1.5;
  s.flight.lap_height_step_m = 0.5;
  s.flight.clearance_margin_m = 0.75;
  s.flight.cruise_speed_mps = 2.5;
  s.visit_canyon_streets = true;
  s.gnss.bias_horizontal_sigma_m = 1.5;
  s.gnss.bias_vertical_sigma_m = 3.0;
  s.gnss.multipath_max_m = 16.0;
  s.gnss.multipath_onset_fraction = 0.15;
  s.gnss.multipath_full_fraction = 0.55;
  s.gnss.dropout_share = 0.03;
  return s;
}

// [P] 14-18-47: raw GNSS RMSE 461.9 m, "contains mostly outlier".
ScenarioConfig outliers() {
  ScenarioConfig s = campus();
  s.name = "outliers";
  s.description =
      "campus flight whose GNSS fixes are mostly gross outliers of hundreds of metres, like [P] 14-18-47 "
      "(raw RMSE 462 m); synthetic campus city";
  s.gnss.outlier_share = 0.75;
  s.gnss.outlier_burst_s = 25.0;
  s.gnss.outlier_min_m = 150.0;
  s.gnss.outlier_max_m = 800.0;
  return s;
}

// [P] IV, forest-fire training at the Javelin Barracks, Elmpt: few buildings,
// much vegetation; the model there came from ALS roofs.
ScenarioConfig vegetation() {
  ScenarioConfig s = campus();
  s.name = "vegetation";
  s.description =
      "forest-fire training site like [P]'s Elmpt sequences: few low buildings among dense trees, model from ALS "
      "roofs only (no CityGML in truth/model/), raw GNSS off by 2-3 m; synthetic vegetation city";
  s.city = city_preset("vegetation");
  s.world = world_preset("vegetation");
  s.flight.height_agl_m = 28.0;
  s.flight.height_variation_m = 3.0;
  s.flight.lap_height_step_m = 0.0;
  s.truth_model.citygml = false;
  s.gnss.bias_horizontal_sigma_m = 2.0;
  s.gnss.bias_vertical_sigma_m = 3.0;
  s.gnss.multipath_max_m = 3.0;
  return s;
}

ScenarioConfig no_magnetometer() {
  ScenarioConfig s = campus();
  s.name = "no-magnetometer";
  s.description =
      "campus flight without magnetometer: attitude.csv has roll/pitch only (yaw 0), dataset.yaml "
      "attitude.has_magnetometer: false, so the grid search must also search yaw ([P] III-C); synthetic campus";
  s.attitude.has_magnetometer = false;
  return s;
}

ScenarioConfig long_flight() {
  ScenarioConfig s = campus();
  s.name = "long";
  s.description =
      "one-hour campus flight for scale (laps over a larger synthetic campus, 512-column LiDAR); about 20 GB";
  s.city.size_x_m = 700.0;
  s.city.size_y_m = 700.0;
  s.flight.duration_s = 3600.0;
  s.flight.loop_radius_fraction = 0.6;
  s.flight.lap_height_step_m = 0.5;
  s.lidar.columns = 512;
  s.gnss.multipath_max_m = 8.0;
  s.gnss.outlier_share = 0.02;
  s.gnss.outlier_burst_s = 10.0;
  return s;
}

// For tests: <= 60 s, 512 columns, a small city.
ScenarioConfig ci() {
  ScenarioConfig s = campus();
  s.name = "ci";
  s.description = "small, fast scenario for tests: 40 s over a 240 m synthetic campus, 512-column LiDAR";
  s.city.size_x_m = 240.0;
  s.city.size_y_m = 240.0;
  s.city.canyon_streets = 1;
  s.flight.duration_s = 40.0;
  s.flight.hover_interval_s = 15.0;
  s.flight.hover_s = 3.0;
  s.lidar.columns = 512;
  s.lidar.max_range_m = 60.0;
  s.truth_model.als_config.density_pts_m2 = 2.0;
  // campus's mild multipath: the dense ci city blocks most of the sky at 10-15 m, so
  // 8 m here gave ~10 m RMSE, beyond the grid search radius R = 8 m the tests exercise.
  s.gnss.multipath_max_m = 4.0;
  s.gnss.outlier_share = 0.05;
  s.gnss.outlier_burst_s = 2.0;
  return s;
}

}  // namespace

ScenarioConfig scenario_preset(const std::string& name) {
  if (name == "campus") return campus();
  if (name == "canyon") return canyon();
  if (name == "outliers") return outliers();
  if (name == "vegetation") return vegetation();
  if (name == "no-magnetometer") return no_magnetometer();
  if (name == "long") return long_flight();
  if (name == "ci") return ci();
  std::string names;
  for (const auto& n : scenario_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("scenario", InputError::field("name"),
                   "unknown scenario '" + name + "', expected one of " + names + " or a .yaml file");
}

void check_scenario(const ScenarioConfig& s, const std::string& source) {
  check_consistency(s.gnss, source);
  try {
    validate(s.lidar);
  } catch (const std::invalid_argument& e) {
    throw InputError(source, InputError::field("lidar"), e.what());
  }
  if (s.flight.limits.min_height_agl_m > s.flight.limits.max_height_agl_m)
    throw InputError(source, InputError::field("flight.limits.min_height_agl_m"),
                     "expected min_height_agl_m <= max_height_agl_m");
  if (s.flight.limits.plan_accel_mps2 > s.flight.limits.max_accel_mps2)
    throw InputError(source, InputError::field("flight.limits.plan_accel_mps2"),
                     "expected plan_accel_mps2 <= max_accel_mps2");
  if (s.flight.cruise_speed_mps > s.flight.limits.max_speed_mps)
    throw InputError(source, InputError::field("flight.cruise_speed_mps"),
                     "expected cruise_speed_mps <= flight.limits.max_speed_mps = " +
                         std::to_string(s.flight.limits.max_speed_mps));
  if (s.city_source == CitySource::kFiles && s.city_files.empty())
    throw InputError(source, InputError::field("city_files"),
                     "expected at least one CityGML / CityJSON file for city_source: files");
  for (std::size_t i = 0; i < s.city_files.size(); ++i)
    if (!std::filesystem::exists(s.city_files[i]))
      throw InputError(source, InputError::field("city_files[" + std::to_string(i) + "]"),
                       "file '" + s.city_files[i] + "' does not exist");
  for (std::size_t i = 0; i < s.dem_files.size(); ++i)
    if (!std::filesystem::exists(s.dem_files[i]))
      throw InputError(source, InputError::field("dem_files[" + std::to_string(i) + "]"),
                       "file '" + s.dem_files[i] + "' does not exist");
  if (!s.lidar_metadata.empty() && !std::filesystem::exists(s.lidar_metadata))
    throw InputError(source, InputError::field("lidar_metadata"),
                     "file '" + s.lidar_metadata + "' does not exist");
}

ScenarioConfig load_scenario(const std::string& name_or_file) {
  const bool is_file = name_or_file.ends_with(".yaml") || name_or_file.ends_with(".yml") ||
                       std::filesystem::is_regular_file(name_or_file);
  if (!is_file) {
    ScenarioConfig s = scenario_preset(name_or_file);
    check_scenario(s, "scenario " + name_or_file);
    return s;
  }
  const YAML::Node root = io::read_yaml_file(name_or_file);
  ScenarioConfig s;
  const std::string base =
      root.IsMap() && root["base"] ? io::config_detail::parse_string(root["base"], name_or_file, "base") : "";
  if (!base.empty()) {
    try {
      s = scenario_preset(base);
    } catch (const InputError& e) {
      throw InputError(name_or_file, io::config_detail::where_key(root["base"].Mark(), "base"), e.message());
    }
    s.base = base;
  }
  io::load_config(root, s, name_or_file);
  check_scenario(s, name_or_file);
  return s;
}

std::string scenario_yaml(const ScenarioConfig& s) {
  std::string head = "# georeg simulation scenario '" + s.name + "'\n";
  if (!s.description.empty()) head += "# " + s.description + "\n";
  head += "# Every parameter of the simulation; edit and run with: georeg simulate --scenario FILE.yaml --out DIR\n";
  return head + io::dump_config(s);
}

}  // namespace georeg::sim
