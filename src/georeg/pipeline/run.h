#pragma once
// `georeg run`: the whole pipeline of DESIGN.md §1 on a dataset folder and a
// built model, composed from the stage runners:
//
//   checks      dataset opened and validated (io), model extent vs raw GNSS
//               (coverage.h) — before any long work
//   odometry +  LiDAR-inertial odometry, semantic filter, local maps; every
//   refine      local map georeferenced as it closes (georef::run_refine):
//               odometry.tum, odometry_scans.csv, local_maps.csv, refined_gnss.csv
//   optimize    spline pose graph with raw GNSS only and with refined GNSS
//               (graph::run_optimize): trajectory_raw_gnss.tum, trajectory.tum,
//               optimize_summary.json
//   outputs     gnss_raw.tum (raw fixes as body positions, world CRS),
//               trajectory.geojson (EPSG:4326), map.las + map.ply
//               (georeferenced_map.h), changes.geojson (change_report.h:
//               where the map stands above / sees below the model),
//               summary.json (counts, timings per
//               stage, version, the settings used)
//
// Output files are written as soon as their stage ends, so an error in a
// later stage keeps what was computed. Errors: InputError naming the file /
// field (bad dataset, a model that does not cover the flight, unusable CRS).
#include <cstddef>
#include <string>
#include <vector>

#include "georeg/georef/refine.h"
#include "georeg/georef/refine_run.h"
#include "georeg/graph/optimize.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_builder.h"
#include "georeg/pipeline/change_report.h"
#include "georeg/pipeline/coverage.h"
#include "georeg/pipeline/georeferenced_map.h"

namespace georeg::pipeline {

/// Everything `georeg run --config FILE.yaml` reads.
struct RunConfig {
  georef::RefineRunConfig stages;  ///< odometry + refine
  graph::OptimizeConfig optimize;
  MapConfig map;
  ChangeConfig changes;
  CoverageConfig coverage;
};
template <class V>
void describe(V& v, RunConfig& c) {
  v.section("odometry", c.stages.odometry, "odometry and local maps ([P] III-B)");
  v.section("refine", c.stages.refine, "georeferencing of each local map ([P] III-C, III-D)");
  v.section("optimize", c.optimize, "spline pose graph ([P] III-E)");
  v.section("map", c.map, "georeferenced point-cloud map (map.las, map.ply)");
  v.section("changes", c.changes, "model-vs-map change report (changes.geojson)");
  v.section("coverage", c.coverage, "check that the model covers the flight, before any long work");
}

struct RunOptions {
  bool quiet = false;          ///< no progress lines
  std::size_t max_scans = 0;   ///< only the first N scans (0 = all)
  bool write_map = true;       ///< map.las / map.ply
};

struct StageTime {
  std::string name;
  double seconds = 0.0;       ///< wall [s]
  double cpu_seconds = 0.0;   ///< process CPU, all threads [s]
};

struct RunResult {
  Coverage coverage;
  georef::RefineRunSummary refine;
  graph::OptimizeRun optimize;
  MapStats map;
  ChangeStats changes;
  std::vector<ChangeRegion> change_regions;
  std::vector<StageTime> stages;
  std::vector<std::string> files;      ///< written, in order
  std::vector<std::string> warnings;
  double seconds = 0.0;                ///< whole run, wall [s]
};

/// The checks that run before any long work: the raw GNSS against the
/// model's extent (InputError below config.coverage.min_fraction). Returns
/// the coverage and appends a warning for a partly covered flight.
Coverage check_inputs(const io::Dataset& dataset, const model::BuiltModel& model, const RunConfig& config,
                      const std::string& model_name, std::vector<std::string>* warnings = nullptr);

/// Runs every stage into out_dir (created); `model_name` names the model in errors.
RunResult run_pipeline(const io::Dataset& dataset, const model::BuiltModel& model, const std::string& model_name,
                       const RunConfig& config, const std::string& out_dir, const RunOptions& options = {});

/// summary.json: version, inputs, counts, timings per stage, warnings, the settings used (YAML text).
std::string run_summary_json(const RunResult& result, const RunConfig& config, const std::string& data_dir,
                             const std::string& model_name);
/// A few lines for the terminal.
std::string run_summary_text(const RunResult& result);

}  // namespace georeg::pipeline
