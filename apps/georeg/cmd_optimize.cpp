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
#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/georef/refine_run.h"
#include "georeg/graph/optimize.h"
#include "georeg/io/config.h"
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
    std::string data, model, out, config_file;
    std::vector<std::string> overrides;
    bool print_config = false, no_raw = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "optimize", "spline pose graph ([P] III-E): odometry, IMU, raw and refined GNSS; writes trajectory.tum "
                  "(refined GNSS), trajectory_raw_gnss.tum (raw GNSS only) and optimize_summary.json");
  cmd->add_option("--data", a->data, "dataset folder (dataset.yaml, scans/, imu.csv, gnss.csv, ...)");
  cmd->add_option("--model", a->model, "model folder of `georeg model build`: runs the refine stage when OUT has "
                                       "no refined_gnss.csv (reused when present)");
  cmd->add_option("--out", a->out, "output folder (odometry outputs are reused or written here)");
  cmd->add_option("--config", a->config_file, "YAML file with settings (see --print-config)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", a->overrides, "override a setting, e.g. --set optimize.graph.knot_dt_s=0.2");
  cmd->add_flag("--print-config", a->print_config, "print the settings (commented YAML) and exit");
  cmd->add_flag("--no-raw", a->no_raw, "skip the raw-GNSS-only mode");
  cmd->callback([a] {
    OptimizeCommandConfig cfg;
    if (!a->config_file.empty()) io::load_config_file(a->config_file, cfg);
    io::apply_config_overrides(cfg, a->overrides);
    if (a->no_raw) cfg.optimize.raw_mode = false;
    if (a->print_config) {
      std::printf("%s", io::dump_config(cfg).c_str());
      return;
    }
    if (a->data.empty()) throw CLI::RequiredError("--data");
    if (a->out.empty()) throw CLI::RequiredError("--out");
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
