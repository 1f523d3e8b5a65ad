// `georeg run`'s pipeline end to end on the first 15 s of the simulated `ci`
// flight (label "flight", not under ASan): every output file, refined GNSS
// that beats raw GNSS, and Table I from the eval module. Then the checks
// before any long work: a model that does not cover the flight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "common/ci_flight.h"
#include "georeg/common/error.h"
#include "georeg/eval/table_one.h"
#include "georeg/io/dataset.h"
#include "georeg/io/las.h"
#include "georeg/model/model_builder.h"
#include "georeg/pipeline/online.h"
#include "georeg/pipeline/run.h"

namespace georeg::pipeline {
namespace {

namespace fs = std::filesystem;

model::BuiltModel ci_model(const io::Dataset& ds) {
  model::ModelSources src;
  src.citygml = {ds.truth_model_dir() + "/city.gml"};
  src.dem = {ds.truth_model_dir() + "/dem.tif"};
  src.quiet = true;
  return model::build_model(src);
}

TEST(PipelineCi, RunWritesEveryOutputAndRefinedBeatsRawGnss) {
  const io::Dataset ds = io::open_dataset(testing::ci_flight());
  const model::BuiltModel model = ci_model(ds);
  const fs::path out = fs::path(GEOREG_BINARY_DIR) / "test_data" / "pipeline_ci_run";
  fs::remove_all(out);
  RunOptions opt;
  opt.quiet = true;
  opt.max_scans = 150;  // 15 s: three local maps
  const RunResult r = run_pipeline(ds, model, "ci model", RunConfig{}, out.string(), opt);
  for (const char* f : {"odometry.tum", "refined_gnss.csv", "trajectory.tum", "trajectory_raw_gnss.tum",
                        "gnss_raw.tum", "trajectory.geojson", "map.las", "map.ply", "optimize_summary.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  ASSERT_GE(r.refine.rows.size(), 2u);
  EXPECT_GE(r.refine.accepted, 1u);
  EXPECT_TRUE(r.optimize.refined.has_value());
  EXPECT_GT(r.map.points_out, 10000u);
  // The map is in the world CRS: LAS header bounds inside the model's extent.
  const io::LasFile las = io::read_las((out / "map.las").string());
  EXPECT_EQ(las.header.point_count, r.map.points_out);
  const Eigen::Vector3d lo = model.origin + model.bounds_map.min(), hi = model.origin + model.bounds_map.max();
  constexpr double kMarginM = 100.0;  // the LiDAR sees past the model's last sample
  EXPECT_TRUE((las.header.min.head<2>().array() > lo.head<2>().array() - kMarginM).all()) << las.header.min.transpose();
  EXPECT_TRUE((las.header.max.head<2>().array() < hi.head<2>().array() + kMarginM).all()) << las.header.max.transpose();

  const eval::TableOne t = eval::evaluate_result(out.string(), ds);
  ASSERT_TRUE(t.raw_gnss.valid() && t.refined.valid() && t.optimised_refined.valid() && t.optimised_raw.valid());
  EXPECT_EQ(t.local_maps.false_accepts, 0u);
  EXPECT_LT(t.refined.rmse_m, 0.5 * t.raw_gnss.rmse_m);
  EXPECT_LT(t.optimised_refined.rmse_m, 0.5 * t.optimised_raw.rmse_m);
  EXPECT_GT(r.stages.size(), 3u);
}

TEST(PipelineCi, OnlinePosesAreEmittedPerScanAndTheRefinedAnchorBeatsRawGnss) {
  const io::Dataset ds = io::open_dataset(testing::ci_flight());
  const model::BuiltModel model = ci_model(ds);
  std::stringstream csv;
  OnlineOptions opt;
  opt.quiet = true;
  opt.max_scans = 150;
  const OnlineResult r = run_online(ds, model, RunConfig{}, csv, opt);
  EXPECT_EQ(r.poses + r.without_anchor, opt.max_scans);
  EXPECT_EQ(r.latency_ms.size(), r.poses);
  EXPECT_GT(r.from_refined, 0u);
  EXPECT_GT(r.p95_latency_ms, 0.0);
  EXPECT_GE(r.p95_latency_ms, r.median_latency_ms);
  // Errors of the emitted poses against truth/scans.tum, per anchor source.
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "scan,t,x,y,z,qx,qy,qz,qw,anchor,latency_ms");
  double se_gnss = 0.0, se_ref = 0.0;
  std::size_t n_gnss = 0, n_ref = 0;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string f[11];
    for (auto& x : f) std::getline(ss, x, ',');
    const double t = std::stod(f[1]);
    const Eigen::Vector3d p(std::stod(f[2]), std::stod(f[3]), std::stod(f[4]));
    const auto it = std::find_if(ds.truth_scans->begin(), ds.truth_scans->end(),
                                 [&](const sensors::StampedPose& s) { return std::abs(s.t - t) < 1e-5; });
    ASSERT_NE(it, ds.truth_scans->end()) << t;
    const double e2 = (p - it->p).squaredNorm();
    (f[9] == "refined" ? se_ref : se_gnss) += e2;
    ++(f[9] == "refined" ? n_ref : n_gnss);
  }
  ASSERT_GT(n_gnss, 0u);
  ASSERT_GT(n_ref, 0u);
  EXPECT_LT(std::sqrt(se_ref / double(n_ref)), 0.5 * std::sqrt(se_gnss / double(n_gnss)));
}

TEST(PipelineCi, AModelThatDoesNotCoverTheFlightFailsBeforeAnyLongWork) {
  const io::Dataset ds = io::open_dataset(testing::ci_flight());
  model::BuiltModel model = ci_model(ds);
  model.origin += Eigen::Vector3d(5000.0, 0.0, 0.0);  // the same model 5 km east
  try {
    check_inputs(ds, model, RunConfig{}, "shifted model");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "shifted model");
    EXPECT_NE(e.message().find("covers the flight"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace georeg::pipeline
