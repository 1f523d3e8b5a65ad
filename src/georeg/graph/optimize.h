#pragma once
// The optimisation stage (`georeg optimize`, [P] III-E, DESIGN.md §6): from a
// dataset folder and the earlier stages' outputs in OUT, builds the spline
// pose graph input and solves it in two modes:
//
//   raw       raw GNSS only (d_a,p with the receiver's covariance x
//             graph.gnss.covariance_inflation, gated
//             against the odometry, see gnss_gate.h) + d_o + e_Delta
//             -> OUT/trajectory_raw_gnss.tum
//   refined   the accepted refined GNSS poses of OUT/refined_gnss.csv (d_a)
//             + raw GNSS kept in at low weight (graph.gnss.weight_with_refined:
//             sigma x 1/sqrt(weight) on top of graph.gnss.covariance_inflation,
//             default 9e-3 x 1/9 = 1e-3 of the receiver's information, ~32x its sigma,
//             so it only bridges stretches without accepted local maps)
//             + d_o + e_Delta -> OUT/trajectory.tum
//
// Without refined_gnss.csv (or without an accepted row) the refined mode does
// not run and OUT/trajectory.tum is the raw-mode trajectory (the summary and
// a warning say so). Both files hold body poses at every scan stamp in the
// world CRS (map + origin). OUT/optimize_summary.json: inputs, per mode the
// anchor T_a and its initialisation, biases, per-residual-type counts and
// whitened statistics, rejected GNSS fixes, the Ceres summary, times, warnings.
//
// The refined rows carry no registration information matrix (DESIGN.md §5),
// so d_a uses the configured sigmas (refined_sigma_m / refined_sigma_rad).
// Relative constraints d_r between local maps need the local maps' surfels,
// which the odometry does not write to disk; this stage does not add them.
//
// Errors: InputError when OUT has no odometry outputs, a file is malformed,
// there are fewer than 2 scans, or there is no absolute information at all
// (no GNSS fix and no accepted refined pose in the scans' time span: the
// trajectory cannot be georeferenced). Gaps (GNSS outages, knots without a
// constraint) give warnings (graph/pose_graph.h), never NaN poses.
#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "georeg/graph/config.h"
#include "georeg/graph/gnss_input.h"
#include "georeg/graph/inputs.h"
#include "georeg/graph/odometry_input.h"
#include "georeg/graph/pose_graph.h"
#include "georeg/io/dataset.h"
#include "georeg/io/refined_gnss.h"
#include "georeg/sensors/measurements.h"

namespace georeg::graph {

struct OptimizeConfig {
  GraphConfig graph;
  OdometryInputConfig odometry_input;
  GnssInputConfig gnss_input;
  double refined_sigma_m = 0.05;    ///< d_a translation sigma of an accepted refined pose [m]
  double refined_sigma_rad = 0.01;  ///< d_a rotation sigma [rad]
  bool raw_mode = true;             ///< also solve with raw GNSS only (trajectory_raw_gnss.tum)
  bool parallel_modes = true;       ///< solve the two modes at the same time, each on half the threads
};
template <class V>
void describe(V& v, OptimizeConfig& c) {
  v.section("graph", c.graph, "spline pose graph ([P] III-E)");
  v.section("odometry_input", c.odometry_input, "odometry outputs and IMU as graph input");
  v.section("gnss_input", c.gnss_input, "raw GNSS as graph input");
  v.field("refined_sigma_m", c.refined_sigma_m,
          "translation sigma of an accepted refined GNSS pose in d_a (refined_gnss.csv has no covariance) [m]")
      .range(1e-6, 1e3);
  v.field("refined_sigma_rad", c.refined_sigma_rad, "rotation sigma of an accepted refined GNSS pose [rad]")
      .range(1e-6, 10.0);
  v.field("raw_mode", c.raw_mode, "also optimise with raw GNSS only (OUT/trajectory_raw_gnss.tum)");
  v.field("parallel_modes", c.parallel_modes,
          "solve the raw-GNSS and the refined-GNSS mode at the same time, each with half of "
          "graph.solver.threads (same results; per-mode CPU figures then include both)");
}

/// Accepted rows of refined_gnss.csv as d_a inputs in the map frame (world - origin).
std::vector<AbsolutePoseInput> refined_to_graph(const std::vector<io::RefinedGnssRow>& rows,
                                                const Eigen::Vector3d& origin, const OptimizeConfig& config);

/// Body poses in the world CRS from map-frame poses.
sensors::Trajectory to_world(const sensors::Trajectory& map_poses, const Eigen::Vector3d& origin);

struct OptimizeRun {
  std::string crs;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  OdometryInputStats odometry;
  GnssInputStats gnss;
  std::size_t gnss_in_span = 0;        ///< raw fixes inside the scans' time span
  bool has_refined_file = false;
  std::size_t refined_rows = 0, refined_accepted = 0;
  std::optional<GraphResult> raw;      ///< raw GNSS only
  std::optional<GraphResult> refined;  ///< refined GNSS (+ raw at low weight)
  double seconds = 0.0;                ///< wall time of the whole stage [s]
  double cpu_seconds = 0.0;            ///< process CPU time of the stage [s]
  std::vector<std::string> warnings;
  /// trajectory.tum's source: the refined mode if it ran, else the raw mode.
  const GraphResult& best() const { return refined ? *refined : *raw; }
};

/// Both modes on an assembled input (base: scans, d_o, e_Delta, raw GNSS;
/// refined: d_a). InputError when neither raw GNSS nor refined poses lie in
/// the scans' time span.
OptimizeRun optimize(const GraphInput& base, const std::vector<AbsolutePoseInput>& refined,
                     const OptimizeConfig& config);

/// The stage: reads OUT/odometry.tum, OUT/odometry_scans.csv (InputError
/// naming the file when missing), OUT/refined_gnss.csv if present, and the
/// dataset's imu.csv / gnss.csv / attitude.csv; runs optimize().
OptimizeRun run_optimize(const io::Dataset& dataset, const std::string& out_dir, const OptimizeConfig& config);

/// Writes OUT/trajectory.tum, OUT/trajectory_raw_gnss.tum (when the raw mode
/// ran) and OUT/optimize_summary.json.
void write_optimize_outputs(const OptimizeRun& run, const std::string& out_dir);

std::string optimize_summary_json(const OptimizeRun& run);
/// A few lines for the terminal.
std::string optimize_summary_text(const OptimizeRun& run);

}  // namespace georeg::graph
