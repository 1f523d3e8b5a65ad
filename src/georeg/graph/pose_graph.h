#pragma once
// The continuous-time spline pose graph ([P] III-E, Fig. "Spline-based Pose
// Graph"): vertices are the knots X of the uniform cubic B-spline T_X(t)
// (odom frame, spacing knot_dt_s), the anchor T_a (odom -> map) and the
// gyro/accel biases (omega_b, alpha_b); T(t) = T_a T_X(t). Edges, each
// whitened with its covariance and under a Huber loss:
//   d_a   refined GNSS poses (6-D)            d_a,p raw GNSS positions (3-D)
//   d_o   scan -> previous keyframe (6-D)     e_Delta IMU between consecutive scans (9-D)
//   d_r   relative poses between local maps (6-D)
// plus the bias random walk between bias segments, a prior keeping T_a's
// roll/pitch gravity aligned, a weak knot smoothness term (second
// differences; scan-rate constraints leave ~2 knots' worth of wiggle
// unobserved) and a weak prior on knots no edge touches.
//
// Gauge: T(t) = T_a T_X(t) is unchanged by T_a G, G^-1 T_X(t) for any G in
// SE(3), and d_o, d_r, d_a, d_a,p only see T(t) or relative poses, so without a
// gauge fix the Jacobian has a 6-D null space (4-D with IMU residuals, whose
// gravity fixes roll and pitch of T_X; the anchor tilt prior also removes 2).
// We hold the first knot x_0 constant (Gauge::kFixFirstKnot): T_X is then
// pinned to the odometry's start and T_a carries the georeferencing.
//
// Biases: constant per flight (imu.bias_segment_s = 0, one block) or
// piecewise constant per bias_segment_s seconds, consecutive blocks tied by
// the bias random walk sigma = rw sqrt(segment). The IMU residual of the
// interval [t_i, t_j] uses the block of t_i.
// Velocities in e_Delta are the spline's derivative dp_X/dt (no velocity states).
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "georeg/geometry/b_spline.h"
#include "georeg/geometry/se3.h"
#include "georeg/graph/anchor_init.h"
#include "georeg/graph/config.h"
#include "georeg/graph/inputs.h"
#include "georeg/sensors/measurements.h"

namespace georeg::graph {

enum class ResidualType : int {
  kAbsolutePose,      ///< d_a
  kAbsolutePosition,  ///< d_a,p
  kOdometry,          ///< d_o
  kImu,               ///< e_Delta
  kRelative,          ///< d_r
  kBiasWalk,
  kAnchorTilt,
  kKnotPrior,
  kSmoothness,
};
inline constexpr std::size_t kNumResidualTypes = 9;
const char* residual_type_name(ResidualType t);

/// Per residual type.
struct ResidualStats {
  std::size_t count = 0;     ///< residual blocks in the problem
  std::size_t rejected = 0;  ///< dropped by a gate (raw GNSS)
  std::size_t outside = 0;   ///< dropped because a time lies outside the spline
  double rms_whitened = 0.0; ///< RMS per component of the whitened residual (1 when consistent)
  double max_whitened = 0.0; ///< largest whitened residual norm
};

/// The optimisation variables.
struct GraphState {
  geometry::CubicBSpline spline;          ///< T_X (body -> odom)
  std::array<double, 7> anchor{0, 0, 0, 1, 0, 0, 0};  ///< T_a [qx qy qz qw x y z]
  std::vector<std::array<double, 6>> biases;          ///< [omega_b, alpha_b] per segment
  double bias_segment_s = 0.0;            ///< 0: one segment

  geometry::SE3d T_a() const { return geometry::SE3d::from_array(anchor.data()); }
  void set_T_a(const geometry::SE3d& T) { T.normalized().to_array(anchor.data()); }
  std::size_t bias_index(double t) const;
  /// T(t) = T_a T_X(t) ([P] III-E), t inside the spline.
  geometry::SE3d pose_map(double t) const { return T_a() * spline.pose(t); }
};

/// Validates the input (InputError naming "graph input" and the entry) and
/// fits the initial T_X to the odometry poses at the scan stamps.
GraphState initial_state(const GraphInput& input, const GraphConfig& config);

/// A built Ceres problem over a state (the state must outlive it).
struct GraphProblem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<std::pair<ResidualType, ceres::ResidualBlockId>> blocks;
  std::array<ResidualStats, kNumResidualTypes> stats{};
  std::size_t unconstrained_knots = 0;  ///< knots no edge touched (got the weak prior)
  std::vector<std::string> warnings;
};

/// Builds the problem. gnss_accepted: per raw fix (empty: all); anchor_constant
/// holds T_a (no absolute information at all).
GraphProblem build_problem(GraphState& state, const GraphInput& input, const GraphConfig& config,
                           const std::vector<bool>& gnss_accepted = {}, bool anchor_constant = false);

/// Fills stats[*].rms_whitened / max_whitened at the current state.
void evaluate_stats(GraphProblem& gp);

struct BiasEstimate {
  double t_begin = 0.0;  ///< segment start [s]
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< omega_b [rad/s]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< alpha_b [m/s^2]
};

struct GraphResult {
  sensors::Trajectory trajectory;   ///< T(t) = T_a T_X(t): body poses in the map frame at the stamps
  geometry::SE3d T_a;               ///< anchor odom -> map
  geometry::CubicBSpline spline;    ///< optimised T_X (odom)
  std::vector<BiasEstimate> biases;
  AnchorInit anchor_init;
  bool georeferenced = false;       ///< false: no absolute constraint, T_a stayed at its initial value
  std::array<ResidualStats, kNumResidualTypes> stats{};
  std::size_t gnss_rejected = 0;    ///< raw fixes rejected by the gate (final set)
  std::size_t unconstrained_knots = 0;
  int solves = 0;                   ///< solves run (1 + re-gates)
  ceres::Solver::Summary summary;   ///< of the last solve
  double seconds = 0.0;             ///< wall time of solve() [s]
  double cpu_seconds = 0.0;         ///< process CPU time during solve() (all threads) [s]
  std::vector<std::string> warnings;
};

/// Initialises the anchor ([P] III-E), gates raw GNSS, builds and solves the
/// graph and returns T(t) at `stamps` (empty: the scan stamps; stamps outside
/// the spline are clamped to it, with a warning). Throws InputError for bad
/// input (see initial_state, build_problem).
GraphResult solve(const GraphInput& input, const GraphConfig& config, std::span<const double> stamps = {});

/// Human readable per-type statistics (one line per type that occurs).
std::string stats_text(const GraphResult& r);

}  // namespace georeg::graph
