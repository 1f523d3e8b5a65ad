// The pose graph end to end on synthetic flights: gauge rank, recovery with
// noisy constraints of each type, anchor initialisation, bad input.
#include <ceres/crs_matrix.h>
#include <gtest/gtest.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "georeg/common/error.h"
#include "georeg/geometry/alignment.h"
#include "georeg/graph/anchor_init.h"
#include "georeg/graph/pose_graph.h"
#include "synthetic_flight.h"

namespace georeg::graph {
namespace {

using testing::FlightOptions;
using testing::make_flight;
using testing::position_rmse;

/// Column rank of the problem's Jacobian (tangent space) at the current state.
struct Rank {
  int rank = 0, cols = 0;
};
Rank jacobian_rank(GraphProblem& gp) {
  // Columns of the variable blocks only (constant blocks have zero columns).
  std::vector<double*> blocks;
  gp.problem->GetParameterBlocks(&blocks);
  std::vector<double*> variable;
  for (double* b : blocks)
    if (!gp.problem->IsParameterBlockConstant(b)) variable.push_back(b);
  ceres::CRSMatrix J;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = variable;
  gp.problem->Evaluate(eo, nullptr, nullptr, nullptr, &J);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r)
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) D(r, J.cols[k]) = J.values[k];
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(D);
  qr.setThreshold(1e-9);
  return {static_cast<int>(qr.rank()), J.num_cols};
}

GraphConfig gauge_test_config(Gauge g) {
  GraphConfig c;
  c.gauge = g;
  c.anchor_tilt_sigma_rad = 0.0;  // the tilt prior alone would remove 2 gauge directions
  return c;
}

/// Raw GNSS only (no refined poses) at the simulator's 5 Hz, for the raw-GNSS mode tests.
FlightOptions raw_gnss_flight(double duration_s) {
  FlightOptions o;
  o.duration_s = duration_s;
  o.refined_period_s = 0.0;
  o.gnss_rate_hz = 5.0;
  return o;
}

FlightOptions small_flight() {
  FlightOptions o;
  o.duration_s = 3.0;
  o.gnss_rate_hz = 2.0;
  o.refined_period_s = 1.0;
  return o;
}

// [P] III-E: T(t) = T_a T_X(t) is invariant under T_a G, G^-1 T_X: 6 gauge
// directions without IMU, 4 with (gravity fixes roll/pitch of T_X); holding x_0 removes them.
TEST(GaugeTest, FirstKnotFixesTheSixDofGauge) {
  FlightOptions o = small_flight();
  o.imu = false;
  const auto f = make_flight(o);
  for (Gauge g : {Gauge::kFixFirstKnot, Gauge::kNone}) {
    const GraphConfig c = gauge_test_config(g);
    GraphState st = initial_state(f.input, c);
    st.set_T_a(f.T_map_odom);
    GraphProblem gp = build_problem(st, f.input, c);
    ASSERT_EQ(gp.unconstrained_knots, 0u);
    const Rank r = jacobian_rank(gp);
    if (g == Gauge::kFixFirstKnot)
      EXPECT_EQ(r.rank, r.cols) << "full column rank with the gauge";
    else
      EXPECT_EQ(r.cols - r.rank, 6) << "rank deficiency without the gauge";
  }
}

TEST(GaugeTest, ImuLeavesFourGaugeDirections) {
  const auto f = make_flight(small_flight());
  for (Gauge g : {Gauge::kFixFirstKnot, Gauge::kNone}) {
    const GraphConfig c = gauge_test_config(g);
    GraphState st = initial_state(f.input, c);
    st.set_T_a(f.T_map_odom);
    GraphProblem gp = build_problem(st, f.input, c);
    const Rank r = jacobian_rank(gp);
    EXPECT_EQ(r.cols - r.rank, g == Gauge::kFixFirstKnot ? 0 : 4);
  }
}

double max_position_error(const geometry::CubicBSpline& truth, const sensors::Trajectory& t) {
  double m = 0.0;
  for (const auto& p : t) m = std::max(m, (p.p - truth.position(p.t)).norm());
  return m;
}

// Noisy constraints of every type on a 20 s flight: the trajectory is recovered
// far below the GNSS noise (0.5 m) and the odometry drift.
TEST(RecoveryTest, AllConstraintTypesRecoverTheTrajectory) {
  FlightOptions o;
  o.duration_s = 20.0;
  o.relative_period_s = 4.0;
  const auto f = make_flight(o);
  GraphConfig c;
  const GraphResult r = solve(f.input, c);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.FullReport();
  EXPECT_TRUE(r.georeferenced);
  EXPECT_EQ(r.anchor_init.source, AnchorSource::kRefined);
  for (ResidualType t : {ResidualType::kAbsolutePose, ResidualType::kAbsolutePosition, ResidualType::kOdometry,
                         ResidualType::kImu, ResidualType::kRelative})
    EXPECT_GT(r.stats[static_cast<int>(t)].count, 0u) << residual_type_name(t);
  // Odometry alone drifts (initial guess after the anchor alignment) ...
  sensors::Trajectory odom;
  for (const auto& s : f.input.scans) {
    const geometry::SE3d T = r.anchor_init.T_a * s.T_odom_body;
    odom.push_back({s.stamp, T.t, T.q});
  }
  const double rmse = position_rmse(f.truth, r.trajectory);
  // GNSS sigma 0.5 m, refined 3 cm every 5 s, odometry random walk in between.
  EXPECT_LT(rmse, 0.1) << stats_text(r) << r.summary.FullReport();
  EXPECT_LT(max_position_error(f.truth, r.trajectory), 0.25);
  // The odometry alone (after the anchor alignment) ends far off; the graph does not.
  EXPECT_GT((odom.back().p - f.truth.position(odom.back().t)).norm(), 0.15);
  EXPECT_LT((r.trajectory.back().p - f.truth.position(r.trajectory.back().t)).norm(), 0.15);
  // Anchor yaw recovered (T_a ~ T_map_odom up to the small offset of the held knot x_0).
  EXPECT_LT(std::abs(geometry::yaw_of(r.T_a.q) - geometry::yaw_of(f.T_map_odom.q)), 0.5 * M_PI / 180);
  // Whitened residuals consistent with the noise (not over-fitted, not off).
  const auto& odo = r.stats[static_cast<int>(ResidualType::kOdometry)];
  EXPECT_GT(odo.rms_whitened, 0.3);
  EXPECT_LT(odo.rms_whitened, 2.0);
  // The gyro bias is observable and recovered.
  ASSERT_EQ(r.biases.size(), 1u);
  EXPECT_LT((r.biases[0].gyro - o.gyro_bias).norm(), 0.5 * o.gyro_bias.norm());
}

// Raw GNSS only (no refined poses): the result is better than raw GNSS itself.
TEST(RecoveryTest, RawGnssOnlyBeatsRawGnss) {
  FlightOptions o = raw_gnss_flight(20.0);
  const auto f = make_flight(o);
  const GraphResult r = solve(f.input, GraphConfig{});
  EXPECT_EQ(r.anchor_init.source, AnchorSource::kRawGnss);
  double raw = 0.0;
  for (const auto& g : f.input.gnss) raw += (g.p_map - f.truth.position(g.t)).squaredNorm();
  raw = std::sqrt(raw / static_cast<double>(f.input.gnss.size()));
  const double rmse = position_rmse(f.truth, r.trajectory);
  EXPECT_LT(rmse, 0.5 * raw) << "raw GNSS RMSE " << raw;
}

// A receiver reports the sigma of its white noise; near buildings a slowly
// varying bias (multipath) ~3x larger dominates. The default covariance
// inflation (9: sigma x 3) lets the odometry keep its shape instead of bending
// towards the biased fixes: better than the receiver's covariance taken at face value.
TEST(RecoveryTest, InflatedGnssCovarianceBeatsTheOptimisticReportedOne) {
  FlightOptions o = raw_gnss_flight(60.0);
  o.gnss_sigma_m = 0.3;
  o.gnss_reported_sigma_m = 0.3;
  o.gnss_bias_sigma_m = 0.9;
  GraphConfig face_value;
  face_value.gnss.covariance_inflation = 1.0;
  double sum9 = 0.0, sum1 = 0.0;
  for (unsigned seed : {7u, 8u, 9u}) {
    o.seed = seed;
    const auto f = make_flight(o);
    const GraphResult r = solve(f.input, GraphConfig{});
    const GraphResult r1 = solve(f.input, face_value);
    ASSERT_TRUE(r.summary.IsSolutionUsable() && r1.summary.IsSolutionUsable());
    // The error's scatter about its mean: the shape the odometry should keep
    // (the mean is the bias averaged over the flight, which raw GNSS cannot reveal).
    auto scatter = [&](const sensors::Trajectory& t) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : t) mean += p.p - f.truth.position(p.t);
      mean /= static_cast<double>(t.size());
      double s = 0.0;
      for (const auto& p : t) s += (p.p - f.truth.position(p.t) - mean).squaredNorm();
      return std::sqrt(s / static_cast<double>(t.size()));
    };
    const double s9 = scatter(r.trajectory), s1 = scatter(r1.trajectory);
    EXPECT_LT(s9, s1) << "seed " << seed << ": scatter about the mean error, inflated " << s9
                      << " m, as reported " << s1 << " m";
    EXPECT_LE(r.summary.iterations.size(), r1.summary.iterations.size()) << "seed " << seed;
    sum9 += s9;
    sum1 += s1;
  }
  // Over the three flights ~0.7x (gcc and clang builds differ per seed, 0.67-0.82x).
  EXPECT_LT(sum9, 0.8 * sum1) << "summed scatter: inflated " << sum9 << " m, as reported " << sum1 << " m";
}

// [P] III-E anchor initialisation: yaw and xy of T_a from refined positions vs
// spline positions, with the odom frame rotated by 30 deg (attitude source yaw error).
TEST(AnchorTest, RecoversThirtyDegreeYawError) {
  for (double yaw_deg : {30.0, -30.0, 150.0}) {
    FlightOptions o;
    o.duration_s = 20.0;
    o.odom_yaw_deg = yaw_deg;
    const auto f = make_flight(o);
    GraphConfig c;
    const GraphState st = initial_state(f.input, c);
    const AnchorInit a = initialize_anchor(st.spline, f.input.refined, f.input.gnss, c);
    EXPECT_EQ(a.source, AnchorSource::kRefined);
    const double dyaw = std::remainder(geometry::yaw_of(a.T_a.q) - yaw_deg * M_PI / 180.0, 2 * M_PI);
    EXPECT_LT(std::abs(dyaw), 0.5 * M_PI / 180.0) << yaw_deg;
    // xy absorbs the odometry drift at the refined stamps (tens of cm here).
    EXPECT_LT((a.T_a.t.head<2>() - f.T_map_odom.t.head<2>()).norm(), 1.0) << yaw_deg;
    // And the whole solve ends on the truth.
    const GraphResult r = solve(f.input, c);
    EXPECT_LT(position_rmse(f.truth, r.trajectory), 0.1) << yaw_deg;
  }
}

TEST(AnchorTest, FallsBackToRawGnssAndToNothing) {
  FlightOptions o;
  o.duration_s = 10.0;
  o.refined_period_s = 0.0;
  const auto f = make_flight(o);
  GraphConfig c;
  const GraphState st = initial_state(f.input, c);
  const AnchorInit raw = initialize_anchor(st.spline, {}, f.input.gnss, c);
  EXPECT_EQ(raw.source, AnchorSource::kRawGnss);
  EXPECT_LT(std::abs(std::remainder(geometry::yaw_of(raw.T_a.q) - M_PI / 6, 2 * M_PI)), 2.0 * M_PI / 180);
  const geometry::SE3d fallback(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
                                Eigen::Vector3d(1, 2, 3));
  const AnchorInit none = initialize_anchor(st.spline, {}, {}, c, fallback);
  EXPECT_EQ(none.source, AnchorSource::kNone);
  EXPECT_LT((none.T_a.t - fallback.t).norm(), 1e-12);
}

// Beyond [P]: gross outliers (300 m) in raw-only mode are rejected and do not drag the trajectory.
TEST(OutlierTest, GrossGnssOutliersAreRejected) {
  FlightOptions o = raw_gnss_flight(20.0);
  o.outlier_share = 0.3;
  o.outlier_m = 300.0;
  const auto f = make_flight(o);
  const std::size_t n_out = static_cast<std::size_t>(std::count(f.gnss_outlier.begin(), f.gnss_outlier.end(), true));
  ASSERT_GT(n_out, 10u);
  const GraphResult r = solve(f.input, GraphConfig{});
  EXPECT_EQ(r.gnss_rejected, n_out);
  EXPECT_EQ(r.stats[static_cast<int>(ResidualType::kAbsolutePosition)].rejected, n_out);
  const double good = position_rmse(f.truth, r.trajectory);
  EXPECT_LT(good, 0.5);
  // Without the gate the Huber loss alone is dragged by the (one-sided) burst.
  GraphConfig no_gate;
  no_gate.gnss.gate_m = 0.0;
  no_gate.robust_anchor_init = false;
  const GraphResult bad = solve(f.input, no_gate);
  EXPECT_GT(position_rmse(f.truth, bad.trajectory), good + 0.3);
}

TEST(BadInputTest, NoScansIsAnInputError) {
  GraphInput in;
  try {
    solve(in, GraphConfig{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scans"), std::string::npos) << e.what();
  }
}

TEST(BadInputTest, TimeGoingBackwardsIsAnInputError) {
  FlightOptions o = small_flight();
  auto f = make_flight(o);
  std::swap(f.input.scans[4].stamp, f.input.scans[5].stamp);
  try {
    solve(f.input, GraphConfig{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scans[5]"), std::string::npos) << e.what();
  }
}

TEST(BadInputTest, UnknownSolverChoicesNameTheField) {
  const auto f = make_flight(small_flight());
  for (const char* field : {"solver.linear_solver", "solver.sparse_library", "solver.trust_region"}) {
    GraphConfig c;
    if (std::string(field) == "solver.linear_solver") c.solver.linear_solver = "qr_please";
    if (std::string(field) == "solver.sparse_library") c.solver.sparse_library = "qr_please";
    if (std::string(field) == "solver.trust_region") c.solver.trust_region = "qr_please";
    try {
      solve(f.input, c);
      FAIL() << "expected InputError for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("qr_please"), std::string::npos) << e.what();
    }
  }
  GraphConfig cholmod;
  cholmod.solver.sparse_library = "suite_sparse";
  const GraphResult r = solve(f.input, cholmod);
  const GraphResult s = solve(f.input, GraphConfig{});
  ASSERT_EQ(r.trajectory.size(), s.trajectory.size());
  for (std::size_t i = 0; i < r.trajectory.size(); ++i)
    EXPECT_NEAR((r.trajectory[i].p - s.trajectory[i].p).norm(), 0.0, 1e-4) << i;
}

TEST(BadInputTest, NonPositiveCovarianceNamesTheEntry) {
  auto f = make_flight(small_flight());
  f.input.gnss[2].covariance(1, 1) = -1.0;
  try {
    solve(f.input, GraphConfig{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gnss[2]"), std::string::npos) << e.what();
  }
}

TEST(BadInputTest, NoGnssAtAllWarnsAndStaysFinite) {
  FlightOptions o = small_flight();
  auto f = make_flight(o);
  f.input.gnss.clear();
  f.input.refined.clear();
  const GraphResult r = solve(f.input, GraphConfig{});
  EXPECT_FALSE(r.georeferenced);
  EXPECT_FALSE(r.warnings.empty());
  EXPECT_LT((r.T_a.t).norm(), 1e-12);  // anchor held at the (identity) initial value
  for (const auto& p : r.trajectory) EXPECT_TRUE(p.p.allFinite() && p.q.coeffs().allFinite());
  // Odometry + IMU only: the trajectory stays near the odometry (odom frame).
  EXPECT_LT((r.trajectory.back().p - f.input.scans.back().T_odom_body.t).norm(), 0.5);
}

TEST(BadInputTest, GnssOutageIsReportedAndBridged) {
  FlightOptions o;
  o.duration_s = 80.0;
  o.refined_period_s = 0.0;
  o.imu = false;  // keep the test fast: odometry bridges the outage
  auto f = make_flight(o);
  std::erase_if(f.input.gnss, [](const AbsolutePositionInput& g) { return g.t > 110.0 && g.t < 170.0; });
  const GraphResult r = solve(f.input, GraphConfig{});
  const bool warned = std::any_of(r.warnings.begin(), r.warnings.end(),
                                  [](const std::string& w) { return w.find("no absolute constraint") != std::string::npos; });
  EXPECT_TRUE(warned);
  EXPECT_LT(position_rmse(f.truth, r.trajectory), 1.0);
}

TEST(BadInputTest, KnotsWithoutConstraintGetAPriorAndAWarning) {
  FlightOptions o = small_flight();
  o.imu = false;
  auto f = make_flight(o);
  // Remove every odometry edge touching [101.0, 101.6]: a gap of knots with no constraint.
  std::erase_if(f.input.odometry, [](const RelativeInput& r) { return r.t_to > 100.9 && r.t_to < 101.8; });
  std::erase_if(f.input.refined, [](const AbsolutePoseInput& a) { return a.t > 100.9 && a.t < 101.8; });
  std::erase_if(f.input.gnss, [](const AbsolutePositionInput& a) { return a.t > 100.9 && a.t < 101.8; });
  const GraphResult r = solve(f.input, GraphConfig{});
  EXPECT_GT(r.unconstrained_knots, 0u);
  EXPECT_GT(r.stats[static_cast<int>(ResidualType::kKnotPrior)].count, 0u);
  EXPECT_FALSE(r.warnings.empty());
  for (const auto& p : r.trajectory) EXPECT_TRUE(p.p.allFinite());
}

TEST(AbsoluteFromRefinementTest, TransformsPoseAndInformation) {
  const geometry::SE3d T_ref(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())),
                             Eigen::Vector3d(10, 20, 1));
  const geometry::SE3d T_ob(Eigen::Quaterniond(Eigen::AngleAxisd(-0.9, Eigen::Vector3d(0.2, 0.1, 1).normalized())),
                            Eigen::Vector3d(5, -3, 2));
  Matrix6d H = Matrix6d::Zero();
  H.diagonal() << 100, 400, 900, 1e4, 2e4, 3e4;
  const AbsolutePoseInput a = absolute_from_refinement(7.0, T_ref, T_ob, H);
  EXPECT_LT((a.T_map_body.t - (T_ref * T_ob).t).norm(), 1e-12);
  // A perturbation delta of T_ref equals Ad(T_ob^-1) delta of the body pose: same Mahalanobis norm.
  geometry::Vec6<double> delta;
  delta << 0.1, -0.2, 0.05, 0.01, 0.02, -0.03;
  const geometry::SE3d moved = T_ref * geometry::se3::exp(delta) * T_ob;
  const geometry::Vec6<double> d_body = geometry::se3::log(geometry::SE3d(a.T_map_body.inverse() * moved));
  EXPECT_NEAR(d_body.dot(a.information * d_body), delta.dot(H * delta), 1e-6 * delta.dot(H * delta));
}

}  // namespace
}  // namespace georeg::graph
