// `georeg odometry`: LiDAR-inertial odometry (or external TUM poses) over a
// dataset folder, keyframes and local maps ([P] III-B); drift against the
// truth when the dataset has truth/scans.tum.
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "stage_config.h"
#include "georeg/common/error.h"
#include "georeg/io/dataset.h"
#include "georeg/odometry/drift.h"
#include "georeg/odometry/output.h"
#include "georeg/odometry/run_odometry.h"

namespace georeg::cli {

void add_odometry_command(CLI::App& app) {
  struct Args {
    std::string data, out, tum;
    ConfigArgs config;
    std::size_t max_scans = 0;
    bool no_local_maps = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "odometry", "LiDAR-inertial odometry over a dataset folder: deskew, scan-to-keyframe registration, keyframes, "
                  "local maps ([P] III-B); writes odometry.tum, keyframes.csv, local_maps.csv");
  cmd->add_option("--data", a->data, "dataset folder (dataset.yaml, scans/, imu.csv, ...)");
  cmd->add_option("--odometry-tum", a->tum, "external odometry: TUM file of body poses in an odom frame (replaces "
                                            "the built-in odometry)")
      ->check(CLI::ExistingFile);
  add_config_options(cmd, a->config, "odometry.keyframes.window=8");
  cmd->add_option("--max-scans", a->max_scans, "process only the first N scans (0 = all)");
  cmd->add_flag("--no-local-maps", a->no_local_maps, "do not build local maps");
  cmd->add_option("--out", a->out, "output folder");
  cmd->callback([a] {
    odometry::OdometryRunConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    require_option(a->data, "--data");
    require_option(a->out, "--out");
    const io::Dataset ds = io::open_dataset(a->data);
    odometry::RunOptions opt;
    opt.external_tum = a->tum;
    opt.quiet = global_options().quiet;
    opt.max_scans = a->max_scans;
    opt.local_maps = !a->no_local_maps;
    odometry::OdometryWriter writer(a->out);
    odometry::RunCallbacks cb;
    cb.on_scan = [&](const odometry::ScanOdometry& o) { writer.write_scan(o); };
    cb.on_local_map = [&](odometry::LocalMap&& m) { writer.write_local_map(m); };
    const odometry::RunSummary sum = odometry::run_odometry(ds, cfg, opt, cb);
    writer.close();
    std::optional<odometry::DriftResult> drift;
    if (ds.truth_scans && writer.trajectory().size() >= 3)
      drift = odometry::evaluate_drift(writer.trajectory(), *ds.truth_scans);
    const odometry::DriftResult* d = drift ? &*drift : nullptr;
    std::ofstream(a->out + "/odometry_summary.json") << odometry::summary_json(sum, d);
    std::printf("%s", odometry::summary_text(sum, d).c_str());
    std::printf("wrote %s/{odometry.tum, odometry_scans.csv, keyframes.csv, local_maps.csv, odometry_summary.json}\n",
                a->out.c_str());
  });
}

}  // namespace georeg::cli
