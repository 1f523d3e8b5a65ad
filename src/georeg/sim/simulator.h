#pragma once
// End-to-end simulation of one scenario into a dataset folder (DESIGN.md §5):
// city -> true world -> true trajectory -> LiDAR scans, IMU, AHRS attitude,
// GNSS -> dataset.yaml, scans/, imu.csv, gnss.csv, attitude.csv and truth/
// (trajectory.tum at >= 200 Hz, scans.tum, model/ with the model files,
// gnss_truth.csv, imu_bias.csv, attitude_error.csv, scenario.yaml), plus
// simulation_summary.json with the figures of BENCHMARKS.md.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "georeg/sim/ouster_metadata.h"
#include "georeg/sim/raycaster.h"
#include "georeg/sim/scenario.h"

namespace georeg::sim {

struct SimulateOptions {
  std::string out_dir;  ///< dataset folder to write (created)
  bool quiet = false;   ///< no progress line
};

/// What a simulation produced, for the terminal, the JSON summary and tests.
struct SimulationSummary {
  std::string scenario, crs, city;  ///< city: "synthetic" or the model files
  std::uint64_t seed = 0;
  double flight_s = 0.0, path_length_m = 0.0;
  TrajectoryCheck trajectory;
  std::size_t scans = 0, points = 0, imu_samples = 0, attitude_samples = 0;
  std::size_t gnss_epochs = 0, gnss_fixes = 0, gnss_outliers = 0, gnss_dropouts = 0;
  double gnss_rmse_h_m = 0.0;             ///< raw GNSS horizontal RMSE over all fixes ([P] Table I "raw GNSS")
  double gnss_rmse_3d_m = 0.0;            ///< raw GNSS 3D RMSE over all fixes
  double gnss_rmse_h_inliers_m = 0.0;     ///< horizontal RMSE without the gross outliers
  double gnss_max_offset_h_m = 0.0;       ///< largest horizontal error of a non-outlier fix
  double gnss_max_multipath_m = 0.0;      ///< largest horizontal multipath offset
  double multipath_mean_open_m = 0.0;     ///< mean |multipath| where the blocked sky is below the onset
  double multipath_mean_blocked_m = 0.0;  ///< mean |multipath| where it is above the ramp's middle
  std::size_t epochs_open = 0, epochs_blocked = 0;
  double sky_blocked_mean = 0.0, sky_blocked_max = 0.0;
  double outlier_share = 0.0;             ///< of fixes
  double dropout_share = 0.0;             ///< of epochs
  std::size_t imu_saturated = 0;
  std::uint64_t dataset_bytes = 0;
  double bytes_per_flight_minute = 0.0;
  /// Buildings the model has and the world lacks (removed) and the reverse
  /// (added): id and footprint centre in the world CRS, for change reports.
  std::vector<std::pair<std::string, Eigen::Vector2d>> removed_buildings, added_buildings;
  double seconds_total = 0.0, seconds_city = 0.0, seconds_world = 0.0, seconds_trajectory = 0.0,
         seconds_model_files = 0.0, seconds_scans = 0.0, seconds_sensors = 0.0;
};

/// The LiDAR beams of a scenario: its lidar_metadata file, else a uniform
/// OS-0-128 model (128 rings from +45° to −45°, no azimuth offsets, Ouster's
/// 27.67 mm beam origin offset and lidar-to-sensor transform).
OusterBeams scenario_beams(const ScenarioConfig& s);

/// What the trajectory generator knows of the true world (map frame): the
/// city bounds, ground and top heights and clearance from the ray caster, the
/// world mesh for thin obstacles, and (s.visit_canyon_streets) two points on
/// every canyon street. A city read from files larger than
/// s.model_city.route.area_m gets a loop area around its densest buildings
/// and, for canyon scenarios, the most sky-blocked street points in it
/// (route_focus.h). `caster` must outlive the result.
FlightEnvironment flight_environment(const ScenarioConfig& s, const City& city, const RayCaster& caster);

/// Runs the scenario. Throws InputError for a bad scenario / impossible
/// flight, std::runtime_error for unwritable output.
SimulationSummary simulate(const ScenarioConfig& scenario, const SimulateOptions& options);

std::string summary_json(const SimulationSummary& s);
/// A few lines for the terminal.
std::string summary_text(const SimulationSummary& s);
/// One Markdown table row of the per-preset figures (issue 4's closing
/// table) and the header (two lines) it belongs under.
std::string summary_markdown_header();
std::string summary_markdown_row(const SimulationSummary& s);

}  // namespace georeg::sim
