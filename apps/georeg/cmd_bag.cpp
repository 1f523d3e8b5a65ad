// `georeg bag-info` and `georeg import-bag`: ROS1 bags as input (bag/import_bag.h).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "stage_config.h"
#include "georeg/bag/import_bag.h"
#include "georeg/io/config.h"

namespace georeg::cli {

std::optional<io::DatasetInfo> load_bag_dataset_info(const std::string& path) {
  if (path.empty()) return std::nullopt;
  io::DatasetInfo info;
  io::load_config_file(path, info);
  return info;
}

void add_bag_command(CLI::App& app) {
  struct Args {
    std::string bag, out, info;
    ConfigArgs config;
  };
  auto info_args = std::make_shared<Args>();
  auto* info = app.add_subcommand("bag-info", "list a ROS1 bag's topics and which ones georeg would use");
  info->add_option("bag", info_args->bag, "ROS1 bag file");
  add_config_options(info, info_args->config, "topics.lidar=/os_cloud_node/points");
  info->callback([a = info_args] {
    bag::BagConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    require_option(a->bag, "bag");
    std::printf("%s", bag::bag_info_text(bag::inspect_bag(a->bag, cfg)).c_str());
  });

  auto import_args = std::make_shared<Args>();
  auto* imp = app.add_subcommand("import-bag", "read a ROS1 bag into a dataset folder (what every stage reads)");
  imp->add_option("bag", import_args->bag, "ROS1 bag file");
  imp->add_option("--out", import_args->out, "dataset folder to write");
  imp->add_option("--info", import_args->info,
                  "dataset.yaml with CRS, origin and sensor setup (extrinsics, lever arm); default: CRS and origin "
                  "from the first GNSS fix, rates measured, extrinsics identity")
      ->check(CLI::ExistingFile);
  add_config_options(imp, import_args->config, "stamp_source=bag");
  imp->callback([a = import_args] {
    bag::BagConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    require_option(a->bag, "bag");
    require_option(a->out, "--out");
    const bag::ImportStats s =
        bag::import_bag(a->bag, a->out, cfg, load_bag_dataset_info(a->info), global_options().quiet);
    std::printf("%s", bag::import_stats_text(s).c_str());
    std::printf("wrote %s\n", a->out.c_str());
  });
}

}  // namespace georeg::cli
