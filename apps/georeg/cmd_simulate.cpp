// `georeg simulate`: writes a simulated dataset folder (DESIGN.md §5) for a
// scenario preset or YAML file, optionally through real model tiles.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "georeg/bag/import_bag.h"
#include "georeg/io/config.h"
#include "georeg/io/dataset.h"
#include "georeg/sim/scenario.h"
#include "georeg/sim/simulator.h"

namespace georeg::cli {

namespace {
struct SimulateArgs {
  std::string scenario, print, out, lidar_metadata, bag;
  std::vector<std::string> city, dem, overrides;
  long long seed = -1;
  bool list = false, no_scans = false, markdown_row = false, markdown_header = false;
};
}  // namespace

void add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate",
                                 "simulate a UAV flight (LiDAR, IMU, attitude, GNSS + ground truth) into a dataset folder");
  cmd->add_option("--scenario", args->scenario, "preset name (see --list) or scenario YAML file");
  cmd->add_option("--print-scenario", args->print,
                  "print a preset (or YAML file) as complete, commented YAML and exit");
  cmd->add_flag("--list", args->list, "list the preset scenarios");
  cmd->add_option("--out", args->out, "dataset folder to write");
  cmd->add_option("--seed", args->seed, "master seed (overrides the scenario's)");
  cmd->add_option("--city", args->city, "fly through these CityGML / CityJSON tiles instead of a synthetic city");
  cmd->add_option("--dem", args->dem, "DEM files for --city (default: synthesised from the buildings)");
  cmd->add_option("--lidar-metadata", args->lidar_metadata, "Ouster metadata JSON for the LiDAR beams");
  cmd->add_option("--set", args->overrides, "override a scenario field, e.g. --set flight.duration_s=60");
  cmd->add_option("--bag", args->bag,
                  "also write the flight as a ROS1 bag (Ouster PointCloud2, Imu, NavSatFix, DJI attitude)");
  cmd->add_flag("--no-scans", args->no_scans, "skip the LiDAR (IMU, attitude, GNSS and truth only)");
  cmd->add_flag("--markdown-row", args->markdown_row,
                "end with one Markdown table row of the figures (bench/sim/preset_table.sh collects them)");
  cmd->add_flag("--markdown-header", args->markdown_header, "print the header of those table rows and exit");
  cmd->callback([args] {
    if (args->list) {
      for (const auto& name : sim::scenario_names())
        std::printf("%-16s %s\n", name.c_str(), sim::scenario_preset(name).description.c_str());
      return;
    }
    if (args->markdown_header) {
      std::puts(sim::summary_markdown_header().c_str());
      return;
    }
    if (!args->print.empty()) {
      std::fputs(sim::scenario_yaml(sim::load_scenario(args->print)).c_str(), stdout);
      return;
    }
    if (args->scenario.empty() || args->out.empty())
      throw CLI::ValidationError("simulate", "--scenario and --out are required (or --print-scenario / --list)");
    sim::ScenarioConfig s = sim::load_scenario(args->scenario);
    io::apply_config_overrides(s, args->overrides);
    if (args->seed >= 0) s.seed = static_cast<std::uint64_t>(args->seed);
    if (!args->city.empty()) {
      s.city_source = sim::CitySource::kFiles;
      s.city_files = args->city;
      s.dem_files = args->dem;
    }
    if (!args->lidar_metadata.empty()) s.lidar_metadata = args->lidar_metadata;
    if (args->no_scans) s.write_scans = false;
    sim::SimulateOptions opt;
    opt.out_dir = args->out;
    opt.quiet = global_options().quiet;
    const sim::SimulationSummary summary = sim::simulate(s, opt);
    std::fputs(sim::summary_text(summary).c_str(), stdout);
    std::printf("  written     %s (summary: %s/simulation_summary.json)\n", args->out.c_str(), args->out.c_str());
    if (!args->bag.empty()) {
      const std::size_t bytes = bag::write_dataset_bag(io::open_dataset(args->out), args->bag, {}, opt.quiet);
      std::printf("  bag         %s (%.1f MB)\n", args->bag.c_str(), double(bytes) / 1e6);
    }
    if (args->markdown_row) std::puts(sim::summary_markdown_row(summary).c_str());
  });
}

}  // namespace georeg::cli
