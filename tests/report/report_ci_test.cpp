// `georeg report` on a real run: the pipeline on the first 6 s of the
// simulated `ci` flight, then the report, opened in headless Chromium
// (label "flight", release only). Chromium must report no console message
// (errors, uncaught exceptions) and every image must decode; the page's own
// check writes data-images-ok="decoded/total" on <body> at load.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "common/ci_flight.h"
#include "common/temp_dir.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_builder.h"
#include "georeg/pipeline/run.h"
#include "georeg/report/report.h"

namespace georeg::report {
namespace {

namespace fs = std::filesystem;

std::string report_ci_read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(ReportCi, TheReportOfARunOpensInHeadlessChromiumWithoutErrorsAndEveryImage) {
  const io::Dataset ds = io::open_dataset(testing::ci_flight());
  model::ModelSources src;
  src.citygml = {ds.truth_model_dir() + "/city.gml"};
  src.dem = {ds.truth_model_dir() + "/dem.tif"};
  src.quiet = true;
  const model::BuiltModel model = model::build_model(src);
  const fs::path dir = georeg::testing::test_temp_dir();
  pipeline::RunOptions opt;
  opt.quiet = true;
  opt.max_scans = 100;  // 10 s: two local maps
  const pipeline::RunConfig cfg;
  const pipeline::RunResult r = pipeline::run_pipeline(ds, model, "ci model", cfg, (dir / "result").string(), opt);
  std::ofstream(dir / "result" / "summary.json") << pipeline::run_summary_json(r, cfg, ds.dir, "ci model");

  ReportInputs in;
  in.result_dir = (dir / "result").string();
  in.dataset = &ds;
  in.model = &model;
  in.name = "ci";
  const ReportOutput out = write_report(in);
  EXPECT_TRUE(out.has_table_one);
  ASSERT_EQ(out.pngs.size(), 3u);
  const std::string html = report_ci_read(out.html);
  EXPECT_NE(html.find("optimised, refined GNSS"), std::string::npos);

  const std::string chromium = GEOREG_CHROMIUM;
  if (chromium.empty() || chromium.find("NOTFOUND") != std::string::npos) {
    if (std::getenv("GEOREG_SKIP_BROWSER_TEST")) GTEST_SKIP() << "no chromium (GEOREG_SKIP_BROWSER_TEST set)";
    FAIL() << "chromium not found at configure time: scripts/setup.sh installs Debian's chromium "
              "(or set GEOREG_SKIP_BROWSER_TEST=1)";
  }
  const fs::path dom = dir / "dom.html", log = dir / "chromium.log";
  const std::string cmd = "'" + chromium + "' --headless --no-sandbox --disable-gpu --disable-dev-shm-usage " +
                          "--user-data-dir='" + (dir / "profile").string() + "' --enable-logging=stderr --v=0 " +
                          "--virtual-time-budget=5000 --dump-dom 'file://" + fs::absolute(out.html).string() +
                          "' > '" + dom.string() + "' 2> '" + log.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << report_ci_read(log);
  const std::string page = report_ci_read(dom), messages = report_ci_read(log);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(page, m, std::regex("data-images-ok=\"(\\d+)/(\\d+)\"")))
      << "the page's load check did not run";
  EXPECT_EQ(m[1].str(), m[2].str()) << "images decoded / total";
  EXPECT_EQ(m[2].str(), "3");
  EXPECT_EQ(messages.find(":CONSOLE"), std::string::npos) << messages;
}

}  // namespace
}  // namespace georeg::report
