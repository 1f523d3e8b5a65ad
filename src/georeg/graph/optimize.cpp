#include "georeg/graph/optimize.h"

#include <ceres/types.h>
#include <nlohmann/json.hpp>

#include <ctime>
#include <filesystem>
#include <future>
#include <fstream>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/geometry/so3.h"
#include "georeg/io/tum.h"

namespace georeg::graph {
namespace {

namespace fs = std::filesystem;

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::size_t count_in_span(const GraphInput& in, const std::vector<double>& times) {
  if (in.scans.empty()) return 0;
  const double t0 = in.scans.front().stamp, t1 = in.scans.back().stamp;
  std::size_t n = 0;
  for (double t : times) n += (t >= t0 && t <= t1) ? 1 : 0;
  return n;
}

nlohmann::json pose_json(const geometry::SE3d& T) {
  nlohmann::json j;
  j["t"] = {T.t.x(), T.t.y(), T.t.z()};
  j["q_xyzw"] = {T.q.x(), T.q.y(), T.q.z(), T.q.w()};
  j["yaw_deg"] = geometry::yaw_of(T.q) * 180.0 / M_PI;
  return j;
}

nlohmann::json result_json(const GraphResult& r) {
  nlohmann::json j;
  j["georeferenced"] = r.georeferenced;
  j["anchor"] = pose_json(r.T_a);
  j["anchor_init"] = {{"source", anchor_source_name(r.anchor_init.source)},
                      {"pairs", r.anchor_init.pairs},
                      {"inliers", r.anchor_init.inliers},
                      {"rms_m", r.anchor_init.rms_m},
                      {"T_a", pose_json(r.anchor_init.T_a)}};
  nlohmann::json biases = nlohmann::json::array();
  for (const auto& b : r.biases)
    biases.push_back({{"t_begin", b.t_begin},
                      {"gyro_radps", {b.gyro.x(), b.gyro.y(), b.gyro.z()}},
                      {"accel_mps2", {b.accel.x(), b.accel.y(), b.accel.z()}}});
  j["biases"] = biases;
  nlohmann::json res;
  for (std::size_t t = 0; t < kNumResidualTypes; ++t) {
    const ResidualStats& s = r.stats[t];
    if (s.count == 0 && s.rejected == 0 && s.outside == 0) continue;
    res[residual_type_name(static_cast<ResidualType>(t))] = {{"count", s.count},
                                                              {"rejected", s.rejected},
                                                              {"outside", s.outside},
                                                              {"rms_whitened", s.rms_whitened},
                                                              {"max_whitened", s.max_whitened}};
  }
  j["residuals"] = res;
  j["gnss_rejected"] = r.gnss_rejected;
  j["unconstrained_knots"] = r.unconstrained_knots;
  j["knots"] = r.spline.num_knots();
  j["solves"] = r.solves;
  const ceres::Solver::Summary& s = r.summary;
  j["solver"] = {{"termination", ceres::TerminationTypeToString(s.termination_type)},
                 {"message", s.message},
                 {"usable", s.IsSolutionUsable()},
                 {"iterations", s.iterations.size()},
                 {"initial_cost", s.initial_cost},
                 {"final_cost", s.final_cost},
                 {"residual_blocks", s.num_residual_blocks},
                 {"parameters", s.num_parameters},
                 {"linear_solver", ceres::LinearSolverTypeToString(s.linear_solver_type_used)},
                 {"threads", s.num_threads_used},
                 {"total_s", s.total_time_in_seconds},
                 {"jacobian_s", s.jacobian_evaluation_time_in_seconds},
                 {"residual_s", s.residual_evaluation_time_in_seconds},
                 {"linear_solver_s", s.linear_solver_time_in_seconds}};
  nlohmann::json costs = nlohmann::json::array();
  for (const auto& it : s.iterations) costs.push_back(it.cost);
  j["solver"]["cost_per_iteration"] = costs;
  j["seconds"] = r.seconds;
  j["cpu_seconds"] = r.cpu_seconds;
  j["warnings"] = r.warnings;
  return j;
}

}  // namespace

std::vector<AbsolutePoseInput> refined_to_graph(const std::vector<io::RefinedGnssRow>& rows,
                                                const Eigen::Vector3d& origin, const OptimizeConfig& config) {
  Matrix6d info = Matrix6d::Zero();
  info.diagonal() << Eigen::Vector3d::Constant(1.0 / (config.refined_sigma_m * config.refined_sigma_m)),
      Eigen::Vector3d::Constant(1.0 / (config.refined_sigma_rad * config.refined_sigma_rad));
  std::vector<AbsolutePoseInput> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const io::RefinedGnssRow& r = rows[i];
    if (!r.accepted) continue;  // the reader guarantees finite poses for accepted rows
    AbsolutePoseInput a;
    a.t = r.t;
    a.T_map_body = geometry::SE3d(r.q_world_body.normalized(), r.p_world - origin);
    a.information = info;
    a.local_map = i;
    out.push_back(a);
  }
  return out;
}

sensors::Trajectory to_world(const sensors::Trajectory& map_poses, const Eigen::Vector3d& origin) {
  sensors::Trajectory w = map_poses;
  for (auto& p : w) p.p += origin;
  return w;
}

OptimizeRun optimize(const GraphInput& base, const std::vector<AbsolutePoseInput>& refined,
                     const OptimizeConfig& config) {
  const Stopwatch watch;
  const double cpu0 = cpu_now();
  OptimizeRun run;
  std::vector<double> tg, tr;
  for (const auto& g : base.gnss) tg.push_back(g.t);
  for (const auto& r : refined) tr.push_back(r.t);
  run.gnss_in_span = count_in_span(base, tg);
  const std::size_t refined_in_span = count_in_span(base, tr);
  run.refined_accepted = refined.size();
  if (base.scans.size() >= 2 && run.gnss_in_span == 0 && refined_in_span == 0)
    throw InputError("optimize", InputError::field("gnss"),
                     "expected raw GNSS fixes or accepted refined GNSS poses inside the scans' time span [" +
                         std::to_string(base.scans.front().stamp) + ", " + std::to_string(base.scans.back().stamp) +
                         "] s, got none: the trajectory cannot be georeferenced");
  const bool solve_raw = (config.raw_mode || refined_in_span == 0) && run.gnss_in_span > 0;
  if ((config.raw_mode || refined_in_span == 0) && run.gnss_in_span == 0)
    run.warnings.push_back("no raw GNSS fix inside the scans' time span: the raw-GNSS mode did not run");
  if (refined_in_span == 0)
    run.warnings.push_back("no accepted refined GNSS pose: trajectory.tum is the raw-GNSS-only result");
  // The two modes are independent problems: with parallel_modes each runs on
  // half of the solver threads at the same time.
  const bool both = solve_raw && refined_in_span > 0;
  GraphConfig graph = config.graph;
  if (both && config.parallel_modes) graph.solver.threads = std::max(1, config.graph.solver.threads / 2);
  auto solve_raw_mode = [&] {
    GraphInput in = base;
    in.refined.clear();
    return solve(in, graph);
  };
  std::future<GraphResult> raw_future;
  if (solve_raw && both && config.parallel_modes) raw_future = std::async(std::launch::async, solve_raw_mode);
  else if (solve_raw) run.raw = solve_raw_mode();
  if (refined_in_span > 0) {
    GraphInput in = base;
    in.refined = refined;
    run.refined = solve(in, graph);
  }
  if (raw_future.valid()) run.raw = raw_future.get();
  run.seconds = watch.seconds();
  run.cpu_seconds = cpu_now() - cpu0;
  return run;
}

OptimizeRun run_optimize(const io::Dataset& ds, const std::string& out_dir, const OptimizeConfig& config) {
  const Stopwatch watch;
  const double cpu0 = cpu_now();
  const fs::path out(out_dir);
  const std::string tum_path = (out / "odometry.tum").string(), scans_path = (out / "odometry_scans.csv").string();
  for (const std::string& p : {tum_path, scans_path})
    if (!fs::exists(p))
      throw InputError(p, "", "expected the odometry outputs (run `georeg odometry --out " + out_dir + "` first)");
  const sensors::Trajectory odom = io::read_tum(tum_path);
  const std::vector<OdometryScanRow> rows = read_odometry_scans(scans_path);

  GraphInput base;
  sensors::ImuNoise noise;
  noise.gyro_noise_density = ds.info.imu.gyro_noise_density;
  noise.accel_noise_density = ds.info.imu.accel_noise_density;
  noise.gyro_bias_random_walk = ds.info.imu.gyro_random_walk;
  noise.accel_bias_random_walk = ds.info.imu.accel_random_walk;
  OdometryInputStats ost = odometry_to_graph_input(odom, rows, ds.imu, noise, config.odometry_input, base, scans_path);
  if (base.scans.size() < 2)
    throw InputError(tum_path, "", "expected at least 2 scan poses, got " + std::to_string(base.scans.size()));
  GnssInputStats gst;
  base.gnss = gnss_to_map(ds, config.gnss_input, &gst);

  std::vector<AbsolutePoseInput> refined;
  const std::string refined_path = (out / "refined_gnss.csv").string();
  const bool has_refined_file = fs::exists(refined_path);
  std::size_t refined_rows = 0;
  if (has_refined_file) {
    const std::vector<io::RefinedGnssRow> rr = io::read_refined_gnss(refined_path);
    refined_rows = rr.size();
    refined = refined_to_graph(rr, ds.info.origin, config);
  }
  OptimizeConfig cfg = config;
  cfg.graph.imu.noise = noise;  // bias random walk between bias segments: the dataset's IMU
  OptimizeRun run = optimize(base, refined, cfg);
  run.crs = ds.info.crs;
  run.origin = ds.info.origin;
  run.odometry = std::move(ost);
  run.gnss = std::move(gst);
  run.has_refined_file = has_refined_file;
  run.refined_rows = refined_rows;
  std::vector<std::string> w = run.odometry.warnings;
  if (config.odometry_input.imu && ds.imu.empty()) w.push_back("no imu.csv samples: the graph runs without e_Delta");
  w.insert(w.end(), run.gnss.warnings.begin(), run.gnss.warnings.end());
  if (!has_refined_file) w.push_back("no " + refined_path + " (run `georeg refine` first): raw GNSS mode only");
  w.insert(w.end(), run.warnings.begin(), run.warnings.end());
  run.warnings = std::move(w);
  run.seconds = watch.seconds();
  run.cpu_seconds = cpu_now() - cpu0;
  return run;
}

std::string optimize_summary_json(const OptimizeRun& run) {
  nlohmann::json j;
  j["crs"] = run.crs;
  j["origin"] = {run.origin.x(), run.origin.y(), run.origin.z()};
  j["inputs"] = {{"scans", run.odometry.scans},
                 {"odometry", run.odometry.odometry},
                 {"imu", run.odometry.imu},
                 {"imu_skipped", run.odometry.imu_skipped},
                 {"gnss_fixes", run.gnss.fixes},
                 {"gnss_no_fix", run.gnss.no_fix},
                 {"gnss_in_span", run.gnss_in_span},
                 {"refined_file", run.has_refined_file},
                 {"refined_rows", run.refined_rows},
                 {"refined_accepted", run.refined_accepted}};
  j["trajectory_tum"] = run.refined ? "refined" : "raw_gnss";
  if (run.raw) j["raw_gnss"] = result_json(*run.raw);
  if (run.refined) j["refined"] = result_json(*run.refined);
  j["seconds"] = run.seconds;
  j["cpu_seconds"] = run.cpu_seconds;
  j["warnings"] = run.warnings;
  return j.dump(2) + "\n";
}

std::string optimize_summary_text(const OptimizeRun& run) {
  std::ostringstream s;
  s << "inputs: " << run.odometry.scans << " scans, " << run.odometry.odometry << " d_o, " << run.odometry.imu
    << " e_Delta, " << run.gnss_in_span << " raw GNSS fixes, " << run.refined_accepted << " accepted of "
    << run.refined_rows << " refined GNSS poses\n";
  auto mode = [&](const char* name, const GraphResult& r) {
    s << name << ": anchor from " << anchor_source_name(r.anchor_init.source) << " (" << r.anchor_init.inliers
      << "/" << r.anchor_init.pairs << " inliers), yaw " << geometry::yaw_of(r.T_a.q) * 180.0 / M_PI << " deg, "
      << r.gnss_rejected << " raw GNSS fixes rejected, " << r.summary.iterations.size() << " iterations ("
      << r.solves << " solves), " << r.seconds << " s wall, " << r.cpu_seconds << " s CPU\n";
    std::istringstream lines(stats_text(r));
    for (std::string l; std::getline(lines, l);) s << "  " << l << "\n";
  };
  if (run.raw) mode("raw GNSS", *run.raw);
  if (run.refined) mode("refined GNSS", *run.refined);
  s << "optimize: " << run.seconds << " s wall, " << run.cpu_seconds << " s CPU\n";
  for (const auto& w : run.warnings) s << "warning: " << w << "\n";
  return s.str();
}

void write_optimize_outputs(const OptimizeRun& run, const std::string& out_dir) {
  const fs::path out(out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out_dir, "", "cannot create the output folder: " + ec.message());
  if (run.raw) io::write_tum((out / "trajectory_raw_gnss.tum").string(), to_world(run.raw->trajectory, run.origin));
  io::write_tum((out / "trajectory.tum").string(), to_world(run.best().trajectory, run.origin));
  std::ofstream f(out / "optimize_summary.json");
  if (!f) throw InputError((out / "optimize_summary.json").string(), "", "cannot create the file");
  f << optimize_summary_json(run);
}

}  // namespace georeg::graph
