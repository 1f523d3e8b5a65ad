#pragma once
// A simulation scenario: every parameter of one simulated flight, as one YAML
// document (flight + city + world + lidar + imu + attitude + gnss sections,
// nesting the world side's configs), so new scenarios are written without
// code. Presets mirror [P] Table I and its forest-fire site (DESIGN.md §7).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "georeg/geo/converter.h"
#include "georeg/io/dataset.h"
#include "georeg/sim/als_writer.h"
#include "georeg/sim/attitude_model.h"
#include "georeg/sim/city_generator.h"
#include "georeg/sim/gnss_model.h"
#include "georeg/sim/imu_model.h"
#include "georeg/sim/lidar_model.h"
#include "georeg/sim/trajectory_generator.h"
#include "georeg/sim/world.h"
#include "georeg/sim/world_from_model.h"

namespace georeg::sim {

/// Where the city comes from.
enum class CitySource : unsigned char {
  kSynthetic = 0,  ///< generate_city(city) — writes its own CityGML/DEM/ALS
  kFiles = 1,      ///< real model tiles city_files (+ dem_files) via city_from_model
};
constexpr auto enum_entries(CitySource) {
  return std::array{std::pair{CitySource::kSynthetic, "synthetic"}, std::pair{CitySource::kFiles, "files"}};
}

/// Which model files truth/model/ receives (write_city_files).
struct TruthModelConfig {
  bool citygml = true;        ///< truth/model/city.gml (CityGML 2.0 LoD2)
  bool citygml_solid = false; ///< also an NRW-style lod2Solid of xlinks
  bool dem = true;            ///< truth/model/dem.tif
  bool als = true;            ///< truth/model/als.las (ALS of the true world)
  AlsConfig als_config;
};
template <class V>
void describe(V& v, TruthModelConfig& c) {
  v.field("citygml", c.citygml, "write truth/model/city.gml (false: the model comes from ALS roofs only)");
  v.field("citygml_solid", c.citygml_solid, "also write an NRW-style lod2Solid whose faces xlink the surfaces");
  v.field("dem", c.dem, "write truth/model/dem.tif (GeoTIFF)");
  v.field("als", c.als, "write truth/model/als.las (ALS scan of the true world, LAS 1.4)");
  v.section("als_config", c.als_config, "airborne laser scan settings");
}

struct ScenarioConfig {
  std::string base;         ///< preset this YAML starts from ("" = defaults)
  std::string name = "custom";
  std::string description;
  std::uint64_t seed = 1;   ///< master seed; every component derives its own stream
  CitySource city_source = CitySource::kSynthetic;
  CityConfig city;
  ModelCityConfig model_city;
  std::vector<std::string> city_files;  ///< CityGML / CityJSON tiles (city_source: files)
  std::vector<std::string> dem_files;   ///< DEM files (optional; else synthesised)
  WorldConfig world;
  FlightConfig flight;
  bool visit_canyon_streets = false;    ///< the auto route passes through the city's canyon streets
  std::string lidar_metadata;           ///< Ouster metadata JSON; "" = uniform 128-beam ±45° OS-0 model
  LidarConfig lidar;
  io::Extrinsic T_body_lidar;           ///< frame of the scan points in the body (IMU) frame
  ImuConfig imu;
  AttitudeConfig attitude;
  GnssConfig gnss;
  geo::GeoConfig geo;                   ///< ellipsoidal <-> world heights of the GNSS output
  TruthModelConfig truth_model;
  double truth_rate_hz = 200.0;         ///< truth/trajectory.tum rate [Hz]
  bool write_scans = true;              ///< false: no LiDAR (fast runs of the GNSS/IMU side)

  ScenarioConfig() { T_body_lidar.translation = Eigen::Vector3d(0.0, 0.0, 0.12); }
};

template <class V>
void describe(V& v, ScenarioConfig& c) {
  v.field("base", c.base, "preset this file starts from (campus, canyon, ...); empty = built-in defaults");
  v.field("name", c.name, "scenario name (written to dataset.yaml and the summary)");
  v.field("description", c.description, "what the scenario mirrors");
  v.field("seed", c.seed, "master seed (city, world, route, lidar, imu, gnss each derive their own stream)");
  v.field("city_source", c.city_source, "synthetic: generate the city below; files: real tiles city_files/dem_files");
  v.section("city", c.city, "synthetic city generator (city_source: synthetic)");
  v.section("model_city", c.model_city, "real model tiles to a city (city_source: files)");
  v.field("city_files", c.city_files, "CityGML / CityJSON tiles for city_source: files");
  v.field("dem_files", c.dem_files, "DEM files for city_source: files (empty: synthesised from the buildings)");
  v.section("world", c.world, "the true world the sensors see (differs from the model)");
  v.section("flight", c.flight, "the UAV flight (true trajectory)");
  v.field("visit_canyon_streets", c.visit_canyon_streets, "the auto route passes through the city's canyon streets");
  v.field("lidar_metadata", c.lidar_metadata,
          "Ouster metadata JSON (e.g. OS-0-128-U1_v2.3.0_1024x10.json); empty = uniform 128-beam +-45 deg model");
  v.section("lidar", c.lidar, "LiDAR simulation (Ouster OS-0-128 like)");
  v.section("T_body_lidar", c.T_body_lidar, "frame of the scan points in the body (IMU) frame");
  v.section("imu", c.imu, "IMU (body frame)");
  v.section("attitude", c.attitude, "AHRS attitude");
  v.section("gnss", c.gnss, "GNSS receiver error model");
  v.section("geo", c.geo, "GNSS geodetic <-> world CRS (heights: undulation from the geoid grid)");
  v.section("truth_model", c.truth_model, "model files written to truth/model/");
  v.field("truth_rate_hz", c.truth_rate_hz, "rate of truth/trajectory.tum [Hz]").range(200.0, 10000.0);
  v.field("write_scans", c.write_scans, "simulate and write LiDAR scans");
}

/// Names of the presets: campus, canyon, outliers, vegetation, no-magnetometer, long, ci.
std::vector<std::string> scenario_names();
/// A preset. Throws InputError(source "scenario", field 'name') listing the names otherwise.
ScenarioConfig scenario_preset(const std::string& name);

/// A preset name or a YAML file (anything ending in .yaml / .yml or naming an
/// existing file). A file may start from a preset with `base: NAME`; keys it
/// leaves out keep the preset's (or default) values. Unknown key, wrong type,
/// value out of range → InputError naming the file, line and key; then
/// check_scenario().
ScenarioConfig load_scenario(const std::string& name_or_file);

/// Consistency checks across fields (gnss, lidar, flight, city files) →
/// InputError(source, field, ...).
void check_scenario(const ScenarioConfig& s, const std::string& source);

/// Complete commented YAML of a scenario (io::dump_config).
std::string scenario_yaml(const ScenarioConfig& s);

}  // namespace georeg::sim
