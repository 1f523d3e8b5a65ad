// `georeg report`: one self-contained HTML file for a `georeg run` output
// folder (report/report.h) — Table I, error over time, the top-down view of
// [P] Fig. 5, timings — plus the figures as PNG beside it. The dataset and
// model default to the ones summary.json names.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "stage_config.h"
#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_cache.h"
#include "georeg/report/report.h"

namespace georeg::cli {

void add_report_command(CLI::App& app) {
  struct Args {
    std::string result, data, model, out, name;
    ConfigArgs config;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "report", "self-contained HTML report of a run: Table I, position error over time, top-down view (model "
                "height map, maps from raw and refined GNSS, local maps), timings; figures also as PNG");
  cmd->add_option("--result", a->result, "output folder of 'georeg run'");
  cmd->add_option("--data", a->data, "its dataset folder (default: the one RESULT/summary.json names)");
  cmd->add_option("--model", a->model, "its model folder (default: the one RESULT/summary.json names)");
  cmd->add_option("--out", a->out, "HTML file to write (default RESULT/report.html; PNGs beside it)");
  cmd->add_option("--name", a->name, "sequence name (default: the result folder's name)");
  add_config_options(cmd, a->config, "map_scan_stride=10");
  cmd->callback([a] {
    report::ReportConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    require_option(a->result, "--result");
    namespace fs = std::filesystem;
    std::string data = a->data, model_dir = a->model;
    const fs::path summary = fs::path(a->result) / "summary.json";
    if ((data.empty() || model_dir.empty()) && fs::exists(summary)) {
      std::ifstream f(summary);
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(f);
      } catch (const nlohmann::json::exception& e) {
        throw InputError(summary.string(), "", std::string("expected a JSON object: ") + e.what());
      }
      if (data.empty()) data = j.value("dataset", std::string());
      if (model_dir.empty()) model_dir = j.value("model", std::string());
    }
    std::optional<io::Dataset> ds;
    if (!data.empty() && fs::is_directory(data)) ds = io::open_dataset(data);
    else spdlog::warn("report: no dataset folder ({}): no Table I, no overlay maps", data.empty() ? "none named" : data);
    std::optional<model::BuiltModel> model;
    if (!model_dir.empty() && fs::exists(model::model_cache_path(model_dir)))
      model = model::load_model_cache(model::model_cache_path(model_dir));
    else spdlog::warn("report: no model cache ({}): no height map", model_dir.empty() ? "none named" : model_dir);

    report::ReportInputs in;
    in.result_dir = a->result;
    in.dataset = ds ? &*ds : nullptr;
    in.model = model ? &*model : nullptr;
    in.out_html = a->out;
    in.name = a->name;
    const report::ReportOutput out = report::write_report(in, cfg);
    for (const auto& n : out.notes) std::printf("note: %s\n", n.c_str());
    std::printf("wrote %s", out.html.c_str());
    for (const auto& p : out.pngs) std::printf(", %s", p.c_str());
    std::printf("\n");
  });
}

}  // namespace georeg::cli
