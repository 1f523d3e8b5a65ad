// georeg command-line interface. Thin: every subcommand calls into a module.
#include <cstdio>
#include <exception>

#include "commands.h"
#include "georeg/common/error.h"
#include "georeg/common/huge_pages.h"
#include "georeg/common/log.h"
#include "georeg/common/version.h"

namespace georeg::cli {
GlobalOptions& global_options() {
  static GlobalOptions opts;
  return opts;
}
}  // namespace georeg::cli

int main(int argc, char** argv) {
  using namespace georeg;
  keep_freed_memory_for_reuse();
  CLI::App app{
      "georeg: georeferences UAV LiDAR maps by registering them against CityGML/CityJSON "
      "building models and a DEM, then fuses odometry, IMU and GNSS in a B-spline pose graph."};
  app.set_version_flag("--version", std::string("georeg ") + kVersion);
  auto& g = cli::global_options();
  app.add_option("--log-level", g.log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  app.add_flag("-q,--quiet", g.quiet, "no progress output (for scripts)");
  app.require_subcommand(1);
  app.parse_complete_callback([&] { set_log_level(g.log_level); });

  cli::add_bag_command(app);
  cli::add_demo_command(app);
  cli::add_eval_command(app);
  cli::add_import_ouster_command(app);
  cli::add_info_command(app);
  cli::add_model_command(app);
  cli::add_odometry_command(app);
  cli::add_optimize_command(app);
  cli::add_refine_command(app);
  cli::add_report_command(app);
  cli::add_run_command(app);
  cli::add_simulate_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const InputError& e) {
    std::fprintf(stderr, "georeg: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "georeg: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
