// `georeg import-ouster`: an Ouster capture (pcap + sensor metadata JSON) as a
// dataset folder (io/ouster_import.h).
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "stage_config.h"
#include "georeg/io/config.h"
#include "georeg/io/ouster_import.h"

namespace georeg::cli {

void add_import_ouster_command(CLI::App& app) {
  struct Args {
    std::string pcap, meta, out, info;
    ConfigArgs config;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "import-ouster", "decode an Ouster pcap (LEGACY, RNG15_RFL8_NIR8 or RNG19_RFL8_SIG16_NIR16 lidar packets, LEGACY IMU "
                       "packets) into a "
                       "dataset folder: scans in the sensor frame with per-point time and ring, imu.csv");
  cmd->add_option("pcap", a->pcap, "capture file (classic libpcap format)")->check(CLI::ExistingFile);
  cmd->add_option("--meta", a->meta, "the sensor's metadata JSON (beam intrinsics, data format)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "dataset folder to write");
  cmd->add_option("--info", a->info,
                  "dataset.yaml supplying crs, origin and description (default: placeholders; the lidar section "
                  "is always taken from the metadata)")
      ->check(CLI::ExistingFile);
  add_config_options(cmd, a->config, "intensity=signal");
  cmd->callback([a] {
    io::OusterScanConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    require_option(a->pcap, "pcap");
    require_option(a->meta, "--meta");
    require_option(a->out, "--out");
    io::DatasetInfo info;
    info.description = "Ouster capture " + a->pcap + " (no GNSS: crs and origin are placeholders)";
    if (!a->info.empty()) io::load_config_file(a->info, info);
    const io::OusterMetadata meta = io::read_ouster_metadata(a->meta);
    std::printf("%s %s, %s, %d x %d\n", meta.prod_line.c_str(), meta.lidar_mode.c_str(),
                io::ouster_profile_name(meta.format.udp_profile_lidar), meta.format.pixels_per_column,
                meta.format.columns_per_frame);
    const io::OusterImportStats s = io::import_ouster_capture(a->pcap, meta, cfg, a->out, info);
    std::printf("%s", io::ouster_import_stats_text(s).c_str());
    std::printf("wrote %s\n", a->out.c_str());
  });
}

}  // namespace georeg::cli
