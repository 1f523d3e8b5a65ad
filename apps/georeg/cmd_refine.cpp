// `georeg refine`: georeferenced local alignment of every local map against
// the model ([P] III-C, III-D) -> OUT/refined_gnss.csv (io/refined_gnss.h).
// Runs the odometry first (as `georeg odometry`, writing its files to OUT) or,
// when OUT/odometry.tum exists, rebuilds the local maps from those poses
// (georef/refine_run.h).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "stage_config.h"
#include "georeg/georef/refine_run.h"

namespace georeg::cli {

void add_refine_command(CLI::App& app) {
  struct Args {
    std::string data, model, out;
    ConfigArgs config;
    georef::RefineRunOptions options;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "refine", "georeference every local map against the model: initial pose from GNSS + attitude, grid search, "
                "plausibility s_W and slippage test ([P] III-C, III-D); writes OUT/refined_gnss.csv");
  cmd->add_option("--data", a->data, "dataset folder (dataset.yaml, scans/, gnss.csv, attitude.csv, ...)");
  cmd->add_option("--model", a->model, "model folder written by 'georeg model build' (or its model.georeg)");
  cmd->add_option("--out", a->out, "output folder (odometry files are written / reused here)");
  add_config_options(cmd, a->config, "refine.grid.step_m=4");
  cmd->add_flag("--debug-hypotheses", a->options.debug_hypotheses,
                "also write OUT/refine_hypotheses.csv (every distinct hypothesis: offset, pose, s_W, kappa)");
  cmd->add_flag("--rerun-odometry", a->options.rerun_odometry, "run the odometry even when OUT/odometry.tum exists");
  cmd->add_option("--max-scans", a->options.max_scans, "process only the first N scans (0 = all)");
  cmd->callback([a] {
    georef::RefineRunConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    // Everything that can be checked is checked before the long work starts.
    const StageInputs in = open_stage_inputs(a->data, a->model, a->out);
    const io::Dataset& ds = in.dataset;
    const model::BuiltModel& model = in.model;
    a->options.quiet = global_options().quiet;
    const auto sum = georef::run_refine(ds, model, cfg, a->out, a->options);
    std::printf("%s", georef::refine_summary_text(sum).c_str());
  });
}

}  // namespace georeg::cli
