// Table I of a hand-made result folder against a hand-made truth: every
// figure is known in advance.
#include "common/temp_dir.h"
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "georeg/common/error.h"
#include "georeg/eval/table_one.h"
#include "georeg/io/dataset.h"
#include "georeg/io/refined_gnss.h"
#include "georeg/io/tum.h"

namespace georeg::eval {
namespace {

namespace fs = std::filesystem;

sensors::StampedPose at(double t, const Eigen::Vector3d& p) {
  sensors::StampedPose s;
  s.t = t;
  s.p = p;
  return s;
}

/// Truth: x = 1000 + t (world CRS), 10 scans at 0, 0.1, ..., 0.9 s.
struct Fixture {
  fs::path root = georeg::testing::test_temp_dir();
  fs::path data = root / "data", result = root / "result";
  Fixture() {
    fs::remove_all(root);
    io::DatasetInfo info;
    io::DatasetWriter w(data.string(), info);
    sensors::Trajectory truth, truth_scans;
    for (int i = 0; i <= 100; ++i) truth.push_back(at(0.01 * i, {1000.0 + 0.01 * i, 2000.0, 50.0}));
    for (int i = 0; i < 10; ++i) {
      sensors::Scan s;
      s.index = std::size_t(i);
      s.stamp = 0.1 * i;
      s.cloud.xyz = {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)};
      w.append_scan(s);
      truth_scans.push_back(at(0.1 * i, {1000.0 + 0.1 * i, 2000.0, 50.0}));
    }
    w.write_truth_trajectory(truth);
    w.write_truth_scans(truth_scans);
    w.close();
    fs::create_directories(result);
  }
  ~Fixture() { fs::remove_all(root); }
  static Eigen::Vector3d truth_at(double t) { return {1000.0 + t, 2000.0, 50.0}; }
};

TEST(TableOne, EveryColumnFromAHandMadeResult) {
  Fixture f;
  // Raw GNSS 3 m east everywhere; optimised raw 1 m north; refined mode 0.1 m up.
  sensors::Trajectory raw, opt_raw, opt_ref, odom;
  for (int i = 0; i < 5; ++i) raw.push_back(at(0.2 * i, Fixture::truth_at(0.2 * i) + Eigen::Vector3d(3, 0, 0)));
  for (int i = 0; i < 10; ++i) {
    const double t = 0.1 * i;
    opt_raw.push_back(at(t, Fixture::truth_at(t) + Eigen::Vector3d(0, 1, 0)));
    opt_ref.push_back(at(t, Fixture::truth_at(t) + Eigen::Vector3d(0, 0, 0.1)));
    odom.push_back(at(t, Eigen::Vector3d(t, 0, 0)));  // a perfect odometry in its own frame
  }
  io::write_tum((f.result / "gnss_raw.tum").string(), raw);
  io::write_tum((f.result / "trajectory_raw_gnss.tum").string(), opt_raw);
  io::write_tum((f.result / "trajectory.tum").string(), opt_ref);
  io::write_tum((f.result / "odometry.tum").string(), odom);
  std::ofstream(f.result / "optimize_summary.json")
      << R"({"trajectory_tum": "refined", "raw_gnss": {"gnss_rejected": 3}, "seconds": 1.5})";
  // Local maps: accepted 0.2 m off, accepted 0.8 m off (false accept), rejected 0.3 m off, rejected 5 m off.
  std::vector<io::RefinedGnssRow> rows(4);
  const double ts[] = {0.2, 0.4, 0.6, 0.8}, off[] = {0.2, 0.8, 0.3, 5.0};
  const bool acc[] = {true, true, false, false};
  for (int i = 0; i < 4; ++i) {
    rows[i].t = ts[i];
    rows[i].p_world = Fixture::truth_at(ts[i]) + Eigen::Vector3d(off[i], 0, 0);
    rows[i].q_world_body = Eigen::Quaterniond::Identity();
    rows[i].accepted = acc[i];
    rows[i].n_hypotheses = 13;
    rows[i].search_ms = 100.0 * (i + 1);
    rows[i].score = 0.9;
    rows[i].kappa_local = rows[i].kappa_model = 10.0;
    if (!acc[i]) rows[i].reason = "implausible";
  }
  io::write_refined_gnss((f.result / "refined_gnss.csv").string(), rows);

  const TableOne t = evaluate_result(f.result.string(), io::open_dataset(f.data.string()), {}, "hand");
  EXPECT_EQ(t.name, "hand");
  EXPECT_EQ(t.raw_gnss.n, 5u);
  EXPECT_NEAR(t.raw_gnss.rmse_m, 3.0, 1e-9);
  EXPECT_NEAR(t.optimised_raw.rmse_m, 1.0, 1e-9);
  EXPECT_NEAR(t.optimised_refined.rmse_m, 0.1, 1e-9);
  EXPECT_EQ(t.optimised_refined.n, 10u);
  EXPECT_NEAR(t.refined.rmse_m, std::sqrt((0.04 + 0.64) / 2.0), 1e-9);
  EXPECT_NEAR((t.refined.mean_m - Eigen::Vector3d(0.5, 0, 0)).norm(), 0.0, 1e-9);  // both accepted maps east
  EXPECT_EQ(t.local_maps.total, 4u);
  EXPECT_EQ(t.local_maps.accepted, 2u);
  EXPECT_EQ(t.local_maps.rejected, 2u);
  EXPECT_EQ(t.local_maps.false_accepts, 1u);
  EXPECT_EQ(t.local_maps.rejected_within, 1u);
  EXPECT_NEAR(t.local_maps.median_search_ms, 250.0, 1e-9);
  EXPECT_EQ(t.gnss_rejected, 3u);
  ASSERT_TRUE(t.odometry_drift.has_value());
  EXPECT_LT(t.odometry_drift->ate_rmse_m, 1e-9);
  ASSERT_EQ(t.seconds.size(), 1u);
  EXPECT_EQ(t.seconds[0].first, "optimize");

  const std::string md = table_one_markdown({t});
  EXPECT_NE(md.find("| hand | 3.000 | 0.583 | 1.000 | 0.100 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| hand | 4 | 2 (50.0 %) | 2 | 1 | 1 | 250 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| hand | +0.500, +0.000, +0.000 (0.500) | +0.000, +0.000, +0.100 (0.100) |"), std::string::npos)
      << md;
  const std::string js = table_one_json(t);
  EXPECT_NE(js.find("\"false_accepts\": 1"), std::string::npos) << js;
  EXPECT_NE(js.find("\"mean_m\""), std::string::npos) << js;
}

TEST(TableOne, RawModeTrajectoryIsNotReportedAsRefinedAndMissingFilesAreNotes) {
  Fixture f;
  sensors::Trajectory opt;
  for (int i = 0; i < 10; ++i) opt.push_back(at(0.1 * i, Fixture::truth_at(0.1 * i)));
  io::write_tum((f.result / "trajectory.tum").string(), opt);
  std::ofstream(f.result / "optimize_summary.json") << R"({"trajectory_tum": "raw_gnss", "seconds": 0.5})";
  const TableOne t = evaluate_result(f.result.string(), io::open_dataset(f.data.string()));
  EXPECT_FALSE(t.optimised_refined.valid());
  EXPECT_FALSE(t.refined.valid());
  EXPECT_FALSE(t.raw_gnss.valid());  // no gnss_raw.tum and no gnss.csv
  EXPECT_GE(t.notes.size(), 3u);
  EXPECT_NE(table_one_markdown({t}).find("| — | — | — | — |"), std::string::npos);
}

TEST(TableOne, ADatasetWithoutTruthOrAMissingResultIsAnInputError) {
  Fixture f;
  fs::remove_all(f.data / "truth");
  EXPECT_THROW(evaluate_result(f.result.string(), io::open_dataset(f.data.string())), InputError);
  Fixture g;
  EXPECT_THROW(evaluate_result((g.root / "nope").string(), io::open_dataset(g.data.string())), InputError);
}

}  // namespace
}  // namespace georeg::eval
