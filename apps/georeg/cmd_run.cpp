// `georeg run`: the whole pipeline (pipeline/run.h) — odometry, filter, local
// maps, grid search + plausibility, refined GNSS, pose graph with raw and
// with refined GNSS, georeferenced trajectory and map — into one folder.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "stage_config.h"
#include "georeg/bag/import_bag.h"
#include "georeg/common/error.h"
#include "georeg/pipeline/online.h"
#include "georeg/pipeline/run.h"

namespace georeg::cli {

void add_run_command(CLI::App& app) {
  struct Args {
    std::string data, model, out, bag, bag_config, info;
    std::vector<std::string> bag_overrides;
    ConfigArgs config;
    pipeline::RunOptions options;
    bool no_map = false, online = false;
    std::string online_out;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "run", "the whole pipeline: odometry, local maps, grid search against the model, refined GNSS, spline pose "
             "graph (raw and refined GNSS); writes trajectory.tum, trajectory_raw_gnss.tum, odometry.tum, "
             "gnss_raw.tum, refined_gnss.csv, trajectory.geojson, map.las, map.ply, summary.json");
  cmd->add_option("--data", a->data, "dataset folder (dataset.yaml, scans/, imu.csv, gnss.csv, attitude.csv)");
  cmd->add_option("--bag", a->bag,
                  "ROS1 bag instead of --data: imported into OUT/dataset first (see 'georeg import-bag')")
      ->excludes(cmd->get_option("--data"));
  cmd->add_option("--bag-config", a->bag_config, "YAML with the bag settings (see 'georeg import-bag --print-config')")
      ->check(CLI::ExistingFile);
  cmd->add_option("--bag-set", a->bag_overrides, "override a bag setting, e.g. --bag-set topics.lidar=/points");
  cmd->add_option("--info", a->info, "with --bag: dataset.yaml with CRS, origin and sensor setup")
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "model folder written by 'georeg model build'");
  cmd->add_option("--out", a->out, "output folder (created)");
  add_config_options(cmd, a->config, "refine.grid.step_m=4");
  cmd->add_option("--max-scans", a->options.max_scans, "process only the first N scans (0 = all)");
  cmd->add_flag("--no-map", a->no_map, "skip map.las / map.ply");
  cmd->add_flag("--online", a->online,
                "online mode: scans in time order, grid searches on worker threads, each scan's georeferenced "
                "pose written at once (CSV) with its latency; no batch pose graph");
  cmd->add_option("--online-out", a->online_out, "online poses CSV (default OUT/online_poses.csv; - = stdout)");
  cmd->callback([a] {
    pipeline::RunConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    if (!a->bag.empty()) {
      require_option(a->model, "--model");
      require_option(a->out, "--out");
      bag::BagConfig bag_cfg;
      if (!a->bag_config.empty()) io::load_config_file(a->bag_config, bag_cfg);
      io::apply_config_overrides(bag_cfg, a->bag_overrides);
      a->data = a->out + "/dataset";
      const bag::ImportStats s =
          bag::import_bag(a->bag, a->data, bag_cfg, load_bag_dataset_info(a->info), global_options().quiet);
      std::printf("%s", bag::import_stats_text(s).c_str());
    }
    // Everything that can be checked is checked before the long work starts.
    const StageInputs in = open_stage_inputs(a->data, a->model, a->out);
    const io::Dataset& ds = in.dataset;
    const model::BuiltModel& model = in.model;
    a->options.quiet = global_options().quiet;
    a->options.write_map = !a->no_map;
    if (a->online) {
      pipeline::check_inputs(ds, model, cfg, a->model);
      std::filesystem::create_directories(a->out);
      const std::string path = a->online_out.empty() ? a->out + "/online_poses.csv" : a->online_out;
      std::ofstream file;
      if (path != "-") {
        file.open(path);
        if (!file) throw InputError(path, "", "cannot write the online poses CSV");
      }
      pipeline::OnlineOptions oo;
      oo.quiet = a->options.quiet || path == "-";
      oo.max_scans = a->options.max_scans;
      const pipeline::OnlineResult r =
          pipeline::run_online(ds, model, cfg, path == "-" ? std::cout : static_cast<std::ostream&>(file), oo);
      std::fprintf(stderr,
                   "online: %zu poses (%zu from raw GNSS + attitude, %zu from refined local maps; %zu scans before "
                   "any GNSS), latency median %.1f ms, 95th percentile %.1f ms; %zu of %zu local maps accepted, "
                   "median %.0f ms from a local map's close to its refinement; %.1f s\n",
                   r.poses, r.from_gnss, r.from_refined, r.without_anchor, r.median_latency_ms, r.p95_latency_ms,
                   r.accepted, r.local_maps, r.median_search_delay_ms, r.seconds);
      if (path != "-") std::fprintf(stderr, "wrote %s\n", path.c_str());
      return;
    }
    const pipeline::RunResult r = pipeline::run_pipeline(ds, model, a->model, cfg, a->out, a->options);
    std::ofstream(a->out + "/summary.json") << pipeline::run_summary_json(r, cfg, a->data, a->model);
    std::printf("%s", pipeline::run_summary_text(r).c_str());
    std::printf("wrote %s (summary.json lists every file)\n", a->out.c_str());
  });
}

}  // namespace georeg::cli
