// `georeg eval`: Table I of [P] for a `georeg run` output folder against the
// ground truth of a simulated dataset (eval/table_one.h); Markdown on stdout
// (or --markdown FILE) and JSON (--json FILE, default RESULT/eval.json).
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "commands.h"
#include "stage_config.h"
#include "georeg/common/error.h"
#include "georeg/eval/table_one.h"
#include "georeg/io/dataset.h"

namespace georeg::cli {

void add_eval_command(CLI::App& app) {
  struct Args {
    std::string result, truth, name, markdown, json;
    ConfigArgs config;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "eval", "Table I of [P] for a run: RMSE of raw GNSS, refined GNSS, optimised with raw and with refined "
              "GNSS against the ground truth; local maps accepted / rejected / false accepts, drift, timings");
  cmd->add_option("--result", a->result, "output folder of 'georeg run'");
  cmd->add_option("--truth", a->truth, "the simulated dataset folder (with truth/)");
  cmd->add_option("--name", a->name, "sequence name in the table (default: the result folder's name)");
  cmd->add_option("--markdown", a->markdown, "also write the Markdown table to this file");
  cmd->add_option("--json", a->json, "JSON output (default RESULT/eval.json)");
  add_config_options(cmd, a->config, "false_accept_m=0.5");
  cmd->callback([a] {
    eval::EvalConfig cfg;
    if (!load_stage_config(a->config, cfg)) return;
    require_option(a->result, "--result");
    require_option(a->truth, "--truth");
    const io::Dataset ds = io::open_dataset(a->truth);
    const eval::TableOne t = eval::evaluate_result(a->result, ds, cfg, a->name);
    const std::string md = eval::table_one_markdown({t}, cfg);
    std::printf("%s", md.c_str());
    const std::string json = a->json.empty() ? a->result + "/eval.json" : a->json;
    std::ofstream(json) << eval::table_one_json(t, cfg);
    if (!a->markdown.empty()) {
      std::ofstream m(a->markdown);
      m << md;
      if (!m) throw InputError(a->markdown, "", "cannot write the Markdown file");
    }
    std::printf("wrote %s\n", json.c_str());
  });
}

}  // namespace georeg::cli
