#pragma once
// Configuration of the spline pose graph ([P] III-E). Every tunable of the
// graph module lives here, with the paper's default where it gives one.
#include <array>
#include <string>
#include <utility>

#include "georeg/geometry/alignment.h"
#include "georeg/sensors/imu_preintegration.h"

namespace georeg::graph {

/// How the gauge (the 6-DoF freedom T_a G, G^-1 T_X that leaves T(t) unchanged) is fixed.
///  kFixFirstKnot: the first knot x_0 is held constant (DESIGN.md §4 "hold the first knot");
///  kNone: nothing is held (only for tests of the gauge: the problem is then rank deficient).
enum class Gauge { kFixFirstKnot, kNone };
constexpr auto enum_entries(Gauge) {
  return std::array{std::pair{Gauge::kFixFirstKnot, "fix_first_knot"}, std::pair{Gauge::kNone, "none"}};
}

/// Huber thresholds a on the norm of the whitened residual ([P] III-E:
/// rho_huber(d^T Sigma^-1 d) = s for s <= a^2, else 2 a sqrt(s) - a^2).
/// Defaults: a = sqrt(chi^2_0.95(dim)), so consistent residuals stay quadratic.
struct RobustConfig {
  double absolute_pose = 3.55;      ///< d_a (refined GNSS pose, 6-D)
  double absolute_position = 2.8;   ///< d_a,p (raw GNSS position, 3-D)
  double odometry = 3.55;           ///< d_o (6-D)
  double imu = 4.11;                ///< e_Delta (9-D)
  double relative = 3.55;           ///< d_r (6-D)
};
template <class V>
void describe(V& v, RobustConfig& c) {
  v.field("absolute_pose", c.absolute_pose, "Huber threshold of d_a [sigma] ([P] III-E)").range(1e-6, 1e6);
  v.field("absolute_position", c.absolute_position, "Huber threshold of d_a,p [sigma]").range(1e-6, 1e6);
  v.field("odometry", c.odometry, "Huber threshold of d_o [sigma]").range(1e-6, 1e6);
  v.field("imu", c.imu, "Huber threshold of the IMU residual e_Delta [sigma]").range(1e-6, 1e6);
  v.field("relative", c.relative, "Huber threshold of d_r [sigma]").range(1e-6, 1e6);
}

/// Raw GNSS (d_a,p) handling, including the gate against gross outliers (beyond [P]).
struct GnssConfig {
  /// Reported covariance x this. A receiver's sigma covers its white noise;
  /// near buildings the error is a slowly varying bias plus multipath, ~3x
  /// the reported sigma per horizontal axis on the simulated flights (campus
  /// 3.6, canyon 2.9, NRW campus 2.8, Berlin 3.9). 9 (sigma x 3): campus
  /// raw-GNSS solve 13 -> 3 LM iterations (0.74 -> 0.33 s), optimised with
  /// raw GNSS 1.94 -> 1.79 m, outliers 1.09 -> 0.92 m; 1 let d_o yield to the
  /// biased fixes, into Huber's linear range (docs/results.md).
  double covariance_inflation = 9.0;
  double min_sigma_m = 0.05;          ///< sigma floor per axis [m]
  double gate_m = 30.0;               ///< reject a fix farther than this from the prediction T_a p_X(t) [m]
  int regate_iterations = 1;          ///< re-gate all fixes against the optimised trajectory
                                      ///< and solve again while the accepted set changes
  /// Raw GNSS information x this when refined poses exist, on top of the
  /// inflation (9e-3 with inflation 9: 1e-3 of the receiver's own
  /// information, ~32x its sigma; raw GNSS only bridges gaps between refined
  /// poses). 1e-2 of the receiver's information (10x its sigma) bent the
  /// trajectory by up to 1 m towards the biased fixes where a flight left the
  /// mapped buildings for 45 s (NRW campus optimised 0.375 -> 0.082 m;
  /// synthetic campus 0.111 -> 0.097 m; docs/results.md).
  double weight_with_refined = 9e-3;
};
template <class V>
void describe(V& v, GnssConfig& c) {
  v.field("covariance_inflation", c.covariance_inflation,
          "multiply the receiver's reported covariance by this").range(1e-6, 1e6);
  v.field("min_sigma_m", c.min_sigma_m, "floor of the per-axis GNSS sigma [m]").range(0.0, 1e6);
  v.field("gate_m", c.gate_m,
          "reject raw GNSS fixes farther than this from the odometry prediction T_a p_X(t) "
          "after the robust anchor initialisation [m] (0: no gate)").range(0.0, 1e9);
  v.field("regate_iterations", c.regate_iterations,
          "after a solve, gate every fix again (same gate_m) against the optimised trajectory and "
          "solve again while the accepted set changes, at most this often (recovers from drift)")
      .range(0, 100);
  v.field("weight_with_refined", c.weight_with_refined,
          "relative weight of raw GNSS when refined poses are present (1: unchanged, "
          "small: raw GNSS stays in at low weight; 1e-3 = ~32x its sigma)").range(1e-12, 1.0);
}

/// Refined GNSS poses (d_a).
struct RefinedConfig {
  double information_scale = 1.0;  ///< registration information x this
  /// Translation sigma added to the covariance [m]. The registration's own
  /// covariance counts every surfel pair as independent (millimetres); what
  /// limits a refined pose is the model's facade error averaged over the facades
  /// in view: ~0.1 m (accepted RMSE 0.09–0.12 m on the synthetic flights).
  /// 0.02 / 0.05 / 0.1 m: optimised RMSE campus 0.103 / 0.103 / 0.111, canyon
  /// 0.055 / 0.051 / 0.047, outliers 0.119 / 0.114 / 0.103 m (docs/results.md).
  double min_sigma_m = 0.1;
  double min_sigma_rad = 0.002;    ///< rotation sigma floor added to the covariance [rad]
};
template <class V>
void describe(V& v, RefinedConfig& c) {
  v.field("information_scale", c.information_scale,
          "scale of the registration information matrix (one unit per surfel pair)").range(1e-12, 1e12);
  v.field("min_sigma_m", c.min_sigma_m, "translation sigma added to the refined pose covariance [m]")
      .range(0.0, 1e6);
  v.field("min_sigma_rad", c.min_sigma_rad, "rotation sigma added to the refined pose covariance [rad]")
      .range(0.0, 10.0);
}

/// IMU residual (e_Delta) and biases.
struct ImuGraphConfig {
  bool enabled = true;                ///< add IMU residuals when preintegrations are given
  double gravity_mps2 = 9.80665;      ///< |g|; g = [0, 0, -|g|] in the gravity-aligned odom frame
  double covariance_inflation = 10.0; ///< preintegration covariance x this (the spline with knots
                                      ///< every knot_dt cannot follow every vibration)
  double min_sigma_p_m = 0.01;        ///< floors added to the [p, R, v] covariance diagonal
  double min_sigma_R_rad = 0.002;
  double min_sigma_v_mps = 0.02;
  double bias_segment_s = 0.0;        ///< 0: one bias pair per flight; > 0: piecewise constant per this [s]
  sensors::ImuNoise noise;            ///< for the bias random walk between segments
};
template <class V>
void describe(V& v, ImuGraphConfig& c) {
  v.field("enabled", c.enabled, "add the preintegrated IMU residuals ([P] III-E e_Delta)");
  v.field("gravity_mps2", c.gravity_mps2, "gravity magnitude; g = [0,0,-g] in the odom frame [m/s^2]")
      .range(0.0, 100.0);
  v.field("covariance_inflation", c.covariance_inflation,
          "multiply the preintegration covariance by this (spline model error)").range(1e-6, 1e6);
  v.field("min_sigma_p_m", c.min_sigma_p_m, "sigma floor of the position part [m]").range(0.0, 1e3);
  v.field("min_sigma_R_rad", c.min_sigma_R_rad, "sigma floor of the rotation part [rad]").range(0.0, 10.0);
  v.field("min_sigma_v_mps", c.min_sigma_v_mps, "sigma floor of the velocity part [m/s]").range(0.0, 1e3);
  v.field("bias_segment_s", c.bias_segment_s,
          "0: gyro/accel biases constant per flight; > 0: piecewise constant over segments of this "
          "length, tied by the bias random walk [s]").range(0.0, 1e6);
  v.section("noise", c.noise, "IMU noise (bias random walk between bias segments)");
}

/// Loop candidates and the 5 % gate ([P] III-E).
struct LoopConfig {
  double gate_fraction = 0.05;    ///< add d_r only if its initial translation < this x path length
  double min_gate_m = 0.0;        ///< ... or below this absolute value [m]
  double spatial_radius_m = 20.0; ///< spatial neighbours: refined positions closer than this [m]
  int time_neighbours = 1;        ///< also pair each local map with this many following ones
};
template <class V>
void describe(V& v, LoopConfig& c) {
  v.field("gate_fraction", c.gate_fraction,
          "relative constraint enters only if its initial translational distance is below this "
          "fraction of the path length between the two local maps ([P] III-E: 5 %)").range(0.0, 1.0);
  v.field("min_gate_m", c.min_gate_m, "... or below this absolute distance [m]").range(0.0, 1e6);
  v.field("spatial_radius_m", c.spatial_radius_m,
          "local maps whose refined positions are closer than this are spatial neighbours [m]")
      .range(0.0, 1e6);
  v.field("time_neighbours", c.time_neighbours, "pair each local map with this many next ones in time")
      .range(0, 1000);
}

struct SolverConfig {
  int max_iterations = 50;
  int threads = 2;
  /// Relative cost change that ends the solve. Campus 166 s: 1e-5 instead of
  /// 1e-6 saves the last LM iteration of each mode (raw 0.50 → 0.42 s, refined
  /// 0.48 → 0.39 s) and moves the trajectories by ≤ 6.2 mm (raw GNSS, whose
  /// error is ~2 m) and ≤ 1.0 mm (refined).
  double function_tolerance = 1e-5;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
  std::string linear_solver = "sparse_normal_cholesky";  ///< or "sparse_schur", "dense_qr"
  double initial_trust_region_radius = 1e8;  ///< Ceres' LM initial radius (1 / initial damping); the
                                             ///< initial state is close (odometry + aligned anchor):
                                             ///< campus 166 s: 7 instead of 16 iterations (Ceres' 1e4)
  std::string trust_region = "levenberg_marquardt";  ///< or "dogleg"
  bool analytic_jacobians = true;  ///< d_o / d_r / e_Delta windows: closed-form spline Jacobians
                                   ///< (analytic_pair_cost.h) instead of per-window AutoDiff
  /// Sparse Cholesky backend: "eigen_sparse" (default) or "suite_sparse" (CHOLMOD). Campus
  /// (11 647 parameters), 4 alternating runs at load ≈ 5: Ceres' linear solver 0.25–0.33 s with
  /// Eigen vs 0.54–0.67 s with CHOLMOD (raw mode, 5 iterations), identical poses.
  std::string sparse_library = "eigen_sparse";
};
template <class V>
void describe(V& v, SolverConfig& c) {
  v.field("max_iterations", c.max_iterations, "Levenberg-Marquardt iterations").range(0, 100000);
  v.field("threads", c.threads, "Ceres threads").range(1, 256);
  v.field("function_tolerance", c.function_tolerance, "Ceres function tolerance").range(0.0, 1.0);
  v.field("gradient_tolerance", c.gradient_tolerance, "Ceres gradient tolerance").range(0.0, 1.0);
  v.field("parameter_tolerance", c.parameter_tolerance, "Ceres parameter tolerance").range(0.0, 1.0);
  v.field("linear_solver", c.linear_solver, "sparse_normal_cholesky, sparse_schur or dense_qr");
  v.field("initial_trust_region_radius", c.initial_trust_region_radius,
          "initial trust region radius (LM: inverse of the initial damping)").range(1e-6, 1e32);
  v.field("trust_region", c.trust_region, "trust region strategy: levenberg_marquardt or dogleg");
  v.field("analytic_jacobians", c.analytic_jacobians,
          "closed-form spline window Jacobians for d_o, d_r and e_Delta (false: AutoDiff per window; same "
          "result, slower)");
  v.field("sparse_library", c.sparse_library, "sparse Cholesky library: suite_sparse or eigen_sparse");
}

/// The anchor's robust alignment: 2000 consensus trials instead of the
/// alignment's 200 (raw GNSS with 75 % gross outliers over 80 s of flight:
/// 200 trials found 1 inlier of 396 and a 665 m wrong anchor, 2000 found 28 and 2.7 m).
inline geometry::AlignmentConfig default_anchor_alignment() {
  geometry::AlignmentConfig a;
  a.robust.consensus_trials = 2000;
  return a;
}

struct GraphConfig {
  double knot_dt_s = 0.1;               ///< knot spacing of T_X ([P] III-E)
  Gauge gauge = Gauge::kFixFirstKnot;
  double anchor_tilt_sigma_rad = 0.01;  ///< prior on T_a's roll/pitch (both frames are gravity
                                        ///< aligned; 0: no prior)
  double unconstrained_knot_sigma = 1.0;  ///< weak prior [m, rad] on knots no residual touches
  double smoothness_sigma_m = 0.05;     ///< sigma of the knot second difference (position) [m]; 0: off
  double smoothness_sigma_rad = 0.02;   ///< ... (rotation) [rad]
  double outage_warning_s = 10.0;       ///< warn about gaps between absolute constraints longer than this
  bool robust_anchor_init = true;       ///< consensus + IRLS anchor alignment (raw GNSS outliers)
  geometry::AlignmentConfig anchor_alignment = default_anchor_alignment();
  RobustConfig huber;
  GnssConfig gnss;
  RefinedConfig refined;
  ImuGraphConfig imu;
  LoopConfig loop;
  SolverConfig solver;
};
template <class V>
void describe(V& v, GraphConfig& c) {
  v.field("knot_dt_s", c.knot_dt_s, "knot spacing of the B-spline T_X [s] ([P] III-E: 0.1 s)").range(1e-3, 10.0);
  v.field("gauge", c.gauge,
          "gauge fix: fix_first_knot (hold knot x_0 so T_a and X cannot drift together) or none");
  v.field("anchor_tilt_sigma_rad", c.anchor_tilt_sigma_rad,
          "sigma of a prior keeping the anchor's roll/pitch at its initial value; odom and map are "
          "both gravity aligned (0: off) [rad]").range(0.0, 10.0);
  v.field("unconstrained_knot_sigma", c.unconstrained_knot_sigma,
          "sigma of the weak prior on knots without any residual (gaps), at their initial value "
          "[m, rad]").range(1e-9, 1e9);
  v.field("smoothness_sigma_m", c.smoothness_sigma_m,
          "sigma of the knots' second difference in position, in the middle knot's frame; regularises "
          "the wiggle that scan-rate constraints leave unobserved (0: off) [m]").range(0.0, 1e6);
  v.field("smoothness_sigma_rad", c.smoothness_sigma_rad,
          "sigma of the knots' second difference in rotation (0: off) [rad]").range(0.0, 1e6);
  v.field("outage_warning_s", c.outage_warning_s,
          "warn when absolute constraints (GNSS, refined) leave a gap longer than this [s]").range(0.0, 1e9);
  v.field("robust_anchor_init", c.robust_anchor_init,
          "initialise the anchor with consensus + IRLS (true) or plain least squares (false)");
  v.section("anchor_alignment", c.anchor_alignment, "yaw + xy alignment of the anchor initialisation");
  v.section("huber", c.huber, "Huber thresholds per residual type");
  v.section("gnss", c.gnss, "raw GNSS positions d_a,p");
  v.section("refined", c.refined, "refined GNSS poses d_a");
  v.section("imu", c.imu, "IMU residual and biases");
  v.section("loop", c.loop, "loop candidates and the 5 % gate");
  v.section("solver", c.solver, "Ceres solver");
}

}  // namespace georeg::graph
