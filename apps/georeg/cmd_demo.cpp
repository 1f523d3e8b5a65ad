// `georeg demo`: the README's main command. Simulates a flight through the
// embedded synthetic city (default `campus`), builds the model from the
// CityGML + DEM files the simulator wrote, runs the whole pipeline and prints
// Table I of [P] for it. Everything goes under --out (default build/demo).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "commands.h"
#include "georeg/common/log.h"
#include "georeg/eval/table_one.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_cache.h"
#include "georeg/pipeline/run.h"
#include "georeg/report/report.h"
#include "georeg/sim/scenario.h"
#include "georeg/sim/simulator.h"

namespace georeg::cli {

void add_demo_command(CLI::App& app) {
  struct Args {
    std::string out = "build/demo", scenario = "campus";
    long long seed = -1;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "demo", "simulate a flight through the embedded synthetic city, build its model, run the whole pipeline and "
              "print Table I ([P]); outputs under --out");
  cmd->add_option("--out", a->out, "folder for the dataset, model, results (default build/demo)");
  cmd->add_option("--scenario", a->scenario, "simulator preset (default campus; ci is the 40 s test flight)");
  cmd->add_option("--seed", a->seed, "simulator seed (default: the scenario's)");
  cmd->callback([a] {
    namespace fs = std::filesystem;
    const bool quiet = global_options().quiet;
    const std::string data = a->out + "/flight", model_dir = a->out + "/model", result = a->out + "/result";
    Stopwatch sw;
    std::printf("demo 1/4: simulating the '%s' flight into %s\n", a->scenario.c_str(), data.c_str());
    sim::ScenarioConfig s = sim::scenario_preset(a->scenario);
    if (a->seed >= 0) s.seed = static_cast<std::uint64_t>(a->seed);
    fs::remove_all(data);
    sim::SimulateOptions so;
    so.out_dir = data;
    so.quiet = quiet;
    const sim::SimulationSummary sim_summary = sim::simulate(s, so);
    const double sim_s = sw.seconds();

    std::printf("demo 2/4: building the model from %s/truth/model\n", data.c_str());
    const io::Dataset ds = io::open_dataset(data);
    model::ModelSources src;
    for (const auto& f : fs::directory_iterator(ds.truth_model_dir())) {
      const std::string ext = f.path().extension().string();
      if (ext == ".gml") src.citygml.push_back(f.path().string());
      if (ext == ".tif") src.dem.push_back(f.path().string());
    }
    src.quiet = quiet;
    const model::BuiltModel model = model::build_model(src);
    model::write_model_outputs(model, model_dir);

    std::printf("demo 3/4: georeg run (odometry, grid search, pose graph, map) into %s\n", result.c_str());
    sw.reset();
    pipeline::RunConfig cfg;
    pipeline::RunOptions ro;
    ro.quiet = quiet;
    const pipeline::RunResult r = pipeline::run_pipeline(ds, model, model_dir, cfg, result, ro);
    std::ofstream(result + "/summary.json") << pipeline::run_summary_json(r, cfg, data, model_dir);
    std::printf("%s", pipeline::run_summary_text(r).c_str());

    std::printf("demo 4/4: Table I against the simulator's ground truth, and the report\n\n");
    const eval::TableOne t = eval::evaluate_result(result, ds, {}, a->scenario);
    const std::string md = eval::table_one_markdown({t});
    std::ofstream(result + "/table_one.md") << md;
    std::ofstream(result + "/eval.json") << eval::table_one_json(t);
    std::printf("%s\n", md.c_str());
    report::ReportInputs ri;
    ri.result_dir = result;
    ri.dataset = &ds;
    ri.model = &model;
    ri.name = a->scenario;
    const report::ReportOutput rep = report::write_report(ri);
    std::printf("flight %.0f s simulated in %.0f s; pipeline %.0f s (%.2fx real time)\n", sim_summary.flight_s, sim_s,
                r.seconds, r.seconds / std::max(sim_summary.flight_s, 1e-9));
    std::printf("results in %s: trajectory.tum, trajectory.geojson (QGIS), map.las (CloudCompare, QGIS), "
                "table_one.md, eval.json\n",
                result.c_str());
    std::printf("report: %s (open it in a browser; figures also as PNG beside it)\n", rep.html.c_str());
  });
}

}  // namespace georeg::cli
