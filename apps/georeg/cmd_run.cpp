// `georeg run`: the whole pipeline (pipeline/run.h) — odometry, filter, local
// maps, grid search + plausibility, refined GNSS, pose graph with raw and
// with refined GNSS, georeferenced trajectory and map — into one folder.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "commands.h"
#include "stage_config.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_cache.h"
#include "georeg/pipeline/run.h"

namespace georeg::cli {

void add_run_command(CLI::App& app) {
  struct Args {
    std::string data, model, out;
    ConfigArgs config;
    pipeline::RunOptions options;
    bool no_map = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "run", "the whole pipeline: odometry, local maps, grid search against the model, refined GNSS, spline pose "
             "graph (raw and refined GNSS); writes trajectory.tum, trajectory_raw_gnss.tum, odometry.tum, "
             "gnss_raw.tum, refined_gnss.csv, trajectory.geojson, map.las, map.ply, summary.json");
  cmd->add_option("--data", a->data, "dataset folder (dataset.yaml, scans/, imu.csv, gnss.csv, attitude.csv)");
  cmd->add_option("--model", a->model, "model folder written by 'georeg model build'");
  cmd->add_option("--out", a->out, "output folder (created)");
  add_config_options(cmd, a->config, "refine.grid.step_m=4");
  cmd->add_option("--max-scans", a->options.max_scans, "process only the first N scans (0 = all)");
  cmd->add_flag("--no-map", a->no_map, "skip map.las / map.ply");
  cmd->callback([a] {
    pipeline::RunConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    require_option(a->data, "--data");
    require_option(a->model, "--model");
    require_option(a->out, "--out");
    // Everything that can be checked is checked before the long work starts.
    const io::Dataset ds = io::open_dataset(a->data);
    const model::BuiltModel model = model::load_model_cache(model::model_cache_path(a->model));
    a->options.quiet = global_options().quiet;
    a->options.write_map = !a->no_map;
    const pipeline::RunResult r = pipeline::run_pipeline(ds, model, a->model, cfg, a->out, a->options);
    std::ofstream(a->out + "/summary.json") << pipeline::run_summary_json(r, cfg, a->data, a->model);
    std::printf("%s", pipeline::run_summary_text(r).c_str());
    std::printf("wrote %s (summary.json lists every file)\n", a->out.c_str());
  });
}

}  // namespace georeg::cli
