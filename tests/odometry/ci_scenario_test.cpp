// Odometry drift on the simulator's `ci` scenario (40 s, 512-column LiDAR,
// small synthetic campus): simulated once into the build tree, then the
// built-in odometry runs over its first 220 scans and is compared with
// truth/scans.tum. Label "flight" (tests/odometry/CMakeLists.txt): not run
// under ASan.
#include <gtest/gtest.h>

#include "common/ci_flight.h"
#include "georeg/common/log.h"
#include "georeg/io/dataset.h"
#include "georeg/odometry/drift.h"
#include "georeg/odometry/run_odometry.h"

namespace georeg::odometry {
namespace {

TEST(OdometryCiScenario, DriftBelowOnePercentWithMargin) {
  const io::Dataset ds = io::open_dataset(testing::ci_flight());
  ASSERT_TRUE(ds.truth_scans.has_value());
  sensors::Trajectory est;
  RunOptions opt;
  opt.quiet = true;
  opt.local_maps = false;
  // The first 22 s (about 60 m of path, both kinds of turns) keep the test
  // near 20 s of CPU in release; `georeg odometry` gives the whole flight.
  opt.max_scans = 220;
  ASSERT_GE(ds.num_scans(), opt.max_scans);
  RunCallbacks cb;
  cb.on_scan = [&](const ScanOdometry& o) {
    est.push_back({o.stamp, o.T_odom_body.translation(), Eigen::Quaterniond(o.T_odom_body.linear())});
  };
  const RunSummary s = run_odometry(ds, OdometryRunConfig{}, opt, cb);
  EXPECT_EQ(s.processed, opt.max_scans);
  EXPECT_EQ(s.registration_rejected, 0u);
  const DriftResult d = evaluate_drift(est, *ds.truth_scans);
  EXPECT_EQ(d.matched, opt.max_scans);
  EXPECT_GT(d.path_length_m, 50.0);
  // [P] / issue 5: <= 1 % of the path for both measures; the test keeps a margin.
  EXPECT_LT(d.ate_rmse_pct, 0.5) << "ATE RMSE " << d.ate_rmse_m << " m over " << d.path_length_m << " m";
  EXPECT_LT(d.rpe_translation_pct, 0.7) << "mean relative translation error over 10-100 m segments";
  spdlog::info("ci drift: ATE RMSE {:.3f} m ({:.3f} %), RPE {:.3f} % ({:.5f} deg/m), {:.1f} ms/scan", d.ate_rmse_m,
               d.ate_rmse_pct, d.rpe_translation_pct, d.rpe_rotation_deg_per_m, s.median_scan_ms);
}

}  // namespace
}  // namespace georeg::odometry
