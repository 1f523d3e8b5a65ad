#pragma once
// The options every stage command shares: --config FILE.yaml, --set key=value
// overrides and --print-config, and the check of required options.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "georeg/io/config.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_cache.h"

namespace georeg::cli {

struct ConfigArgs {
  std::string file;
  std::vector<std::string> overrides;
  bool print = false;
};

/// Adds --config, --set (with an example key) and --print-config to cmd.
inline void add_config_options(CLI::App* cmd, ConfigArgs& a, const std::string& set_example) {
  cmd->add_option("--config", a.file, "YAML file with settings (see --print-config); an unknown key is an error")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", a.overrides, "override a setting, e.g. --set " + set_example);
  cmd->add_flag("--print-config", a.print, "print the settings (commented YAML, paper defaults) and exit");
}

/// Loads the file and overrides into cfg. With --print-config prints the
/// result and returns false (the command stops there).
template <class Config>
bool load_stage_config(const ConfigArgs& a, Config& cfg) {
  if (!a.file.empty()) io::load_config_file(a.file, cfg);
  io::apply_config_overrides(cfg, a.overrides);
  if (a.print) {
    std::printf("%s", io::dump_config(cfg).c_str());
    return false;
  }
  return true;
}

/// CLI11's "option required" error for an empty value.
inline void require_option(const std::string& value, const char* option) {
  if (value.empty()) throw CLI::RequiredError(option);
}

/// The inputs of the stages that need a dataset, a model and an output folder
/// (refine, run): the three options checked, the dataset opened and validated,
/// the model cache loaded — all before any long work.
struct StageInputs {
  io::Dataset dataset;
  model::BuiltModel model;
};
inline StageInputs open_stage_inputs(const std::string& data, const std::string& model_dir, const std::string& out) {
  require_option(data, "--data");
  require_option(model_dir, "--model");
  require_option(out, "--out");
  // Braced initialisation runs left to right: the dataset is checked first.
  return StageInputs{io::open_dataset(data), model::load_model_cache(model::model_cache_path(model_dir))};
}

}  // namespace georeg::cli
