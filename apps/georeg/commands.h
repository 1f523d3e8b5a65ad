#pragma once
// Each subcommand lives in its own cmd_<name>.cpp and registers itself here.
// The CLI stays thin: parse arguments, call the module or pipeline, report.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "georeg/io/dataset.h"

namespace georeg::cli {

// Global options every subcommand can read.
struct GlobalOptions {
  std::string log_level = "info";
  bool quiet = false;
};
GlobalOptions& global_options();

// Registration functions, one per cmd_<name>.cpp (keep alphabetical).
void add_bag_command(CLI::App& app);  // bag-info, import-bag
void add_demo_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_import_ouster_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_model_command(CLI::App& app);
void add_odometry_command(CLI::App& app);
void add_optimize_command(CLI::App& app);
void add_refine_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_simulate_command(CLI::App& app);

/// --info FILE of import-bag and run --bag: a dataset.yaml, or none.
std::optional<io::DatasetInfo> load_bag_dataset_info(const std::string& path);

}  // namespace georeg::cli
