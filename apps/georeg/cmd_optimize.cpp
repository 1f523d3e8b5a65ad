// `georeg optimize`: the spline pose graph over a dataset ([P] III-E) in two
// modes (raw GNSS only; refined GNSS with raw GNSS at low weight), see
// graph/optimize.h. Without OUT/refined_gnss.csv and with --model it runs
// the refine stage first (georef::run_refine, as `georeg refine`); runs the
// odometry when OUT has no odometry.tum (the same code path as `georeg
// odometry`); reuses both outputs when present.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "stage_config.h"
#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/georef/refine_run.h"
#include "georeg/graph/optimize.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_cache.h"
#include "georeg/odometry/output.h"
#include "georeg/odometry/run_odometry.h"

namespace georeg::cli {
namespace {

/// Everything `georeg optimize --config FILE.yaml` reads.
struct OptimizeCommandConfig {
  georef::RefineRunConfig stages;  ///< odometry + refine, used only when their outputs are missing in OUT
  graph::OptimizeConfig optimize;
};
template <class V>
void describe(V& v, OptimizeCommandConfig& c) {
  v.section("odometry", c.stages.odometry, "odometry settings (used when OUT/odometry.tum is missing)");
  v.section("refine", c.stages.refine, "refine settings (used with --model when OUT/refined_gnss.csv is missing)");
  v.section("optimize", c.optimize, "pose graph optimisation ([P] III-E)");
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  struct Args {
    std::string data, model, out;
    ConfigArgs config;
    bool no_raw = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "optimize", "spline pose graph ([P] III-E): odometry, IMU, raw and refined GNSS; writes trajectory.tum "
                  "(refined GNSS), trajectory_raw_gnss.tum (raw GNSS only) and optimize_summary.json");
  cmd->add_option("--data", a->data, "dataset folder (dataset.yaml, scans/, imu.csv, gnss.csv, ...)");
  cmd->add_option("--model", a->model, "model folder of `georeg model build`: runs the refine stage when OUT has "
                                       "no refined_gnss.csv (reused when present)");
  cmd->add_option("--out", a->out, "output folder (odometry outputs are reused or written here)");
  add_config_options(cmd, a->config, "optimize.graph.knot_dt_s=0.2");
  cmd->add_flag("--no-raw", a->no_raw, "skip the raw-GNSS-only mode");
  cmd->callback([a] {
    OptimizeCommandConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    if (a->no_raw) cfg.optimize.raw_mode = false;
    require_option(a->data, "--data");
    require_option(a->out, "--out");
    if (!a->model.empty() && !std::filesystem::is_directory(a->model))
      throw InputError(a->model, "", "expected the model folder of `georeg model build`");
    const io::Dataset ds = io::open_dataset(a->data);
    const std::string out = a->out;

    const bool has_refined = std::filesystem::exists(std::filesystem::path(out) / "refined_gnss.csv");
    if (!has_refined && !a->model.empty()) {
      std::printf("no %s/refined_gnss.csv: running the refine stage first\n", out.c_str());
      const model::BuiltModel model = model::load_model_cache(model::model_cache_path(a->model));
      georef::RefineRunOptions ro;
      ro.quiet = global_options().quiet;
      const georef::RefineRunSummary rs = georef::run_refine(ds, model, cfg.stages, out, ro);
      std::printf("%s", georef::refine_summary_text(rs).c_str());
    }
    if (!std::filesystem::exists(std::filesystem::path(out) / "odometry.tum")) {
      std::printf("no %s/odometry.tum: running the odometry first\n", out.c_str());
      odometry::RunOptions opt;
      opt.quiet = global_options().quiet;
      odometry::OdometryWriter writer(out);
      odometry::RunCallbacks cb;
      cb.on_scan = [&](const odometry::ScanOdometry& o) { writer.write_scan(o); };
      cb.on_local_map = [&](odometry::LocalMap&& m) { writer.write_local_map(m); };
      const odometry::RunSummary sum = odometry::run_odometry(ds, cfg.stages.odometry, opt, cb);
      writer.close();
      std::ofstream(out + "/odometry_summary.json") << odometry::summary_json(sum);
      std::printf("%s", odometry::summary_text(sum).c_str());
    }
    if (!std::filesystem::exists(std::filesystem::path(out) / "refined_gnss.csv"))
      std::printf("no %s/refined_gnss.csv (give --model to run the refine stage): raw GNSS only\n", out.c_str());

    const graph::OptimizeRun run = graph::run_optimize(ds, out, cfg.optimize);
    graph::write_optimize_outputs(run, out);
    std::printf("%s", graph::optimize_summary_text(run).c_str());
    std::printf("wrote %s/{trajectory.tum%s, optimize_summary.json}\n", out.c_str(),
                run.raw ? ", trajectory_raw_gnss.tum" : "");
  });
}

}  // namespace georeg::cli
