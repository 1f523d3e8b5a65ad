// Position errors against an interpolated truth.
#include <gtest/gtest.h>

#include <cmath>

#include "georeg/eval/trajectory_error.h"

namespace georeg::eval {
namespace {

sensors::StampedPose at(double t, double x, double y = 0.0, double z = 0.0) {
  sensors::StampedPose p;
  p.t = t;
  p.p = {x, y, z};
  return p;
}

TEST(TrajectoryError, TruthIsInterpolatedLinearlyAndGapsAndOutsideAreUnmatched) {
  const sensors::Trajectory truth{at(0.0, 0.0), at(1.0, 10.0), at(3.0, 30.0)};
  EXPECT_NEAR(position_at(truth, 0.25, 1.5)->x(), 2.5, 1e-12);
  EXPECT_NEAR(position_at(truth, 1.0, 1.5)->x(), 10.0, 1e-12);
  EXPECT_FALSE(position_at(truth, 2.0, 1.5));   // 2 s gap > 1.5 s
  EXPECT_TRUE(position_at(truth, 2.0, 2.5));
  EXPECT_FALSE(position_at(truth, -0.1, 10.0));
  EXPECT_FALSE(position_at(truth, 3.1, 10.0));
  EXPECT_FALSE(position_at({}, 0.0, 10.0));
}

TEST(TrajectoryError, RmseMaxAndHorizontalRmseOfKnownOffsets) {
  const sensors::Trajectory truth{at(0.0, 0.0), at(10.0, 100.0)};
  // Errors (3, 4, 0) -> 5 m and (0, 0, 1) -> 1 m; one pose outside.
  const sensors::Trajectory est{at(1.0, 13.0, 4.0), at(2.0, 20.0, 0.0, 1.0), at(11.0, 0.0)};
  const PositionError e = position_error(est, truth, 20.0);
  EXPECT_EQ(e.n, 2u);
  EXPECT_EQ(e.unmatched, 1u);
  EXPECT_NEAR(e.rmse_m, std::sqrt((25.0 + 1.0) / 2.0), 1e-12);
  EXPECT_NEAR(e.rmse_2d_m, std::sqrt(25.0 / 2.0), 1e-12);
  EXPECT_NEAR(e.max_m, 5.0, 1e-12);
  EXPECT_NEAR((e.mean_m - Eigen::Vector3d(1.5, 2.0, 0.5)).norm(), 0.0, 1e-12);  // the shared part
  const PositionError none = position_error({at(20.0, 0.0)}, truth, 20.0);
  EXPECT_FALSE(none.valid());
  EXPECT_TRUE(std::isnan(none.rmse_m));
  EXPECT_TRUE(none.mean_m.hasNaN());
}

}  // namespace
}  // namespace georeg::eval
