#pragma once
// The true UAV trajectory: a smooth, dynamically plausible multirotor flight
// through the true world (DESIGN.md §7). Pipeline:
//   route (waypoints given, or planned through free space around the city:
//   a loop through the streets, flown several laps so places are revisited)
//   -> fillet corners, speed profile under speed / acceleration limits,
//      hovers with yaw turns -> jerk-limiting smoothing
//   -> attitude of a multirotor (thrust along a − g, yaw from the track)
//   -> a cumulative cubic B-spline (geometry/b_spline.h), the truth
//   -> checks: speed, acceleration, jerk, height above ground, clearance.
// Everything in the map frame (world − origin, z up, gravity along −z).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "georeg/geometry/b_spline.h"
#include "georeg/sensors/measurements.h"
#include "georeg/sim/world.h"

namespace georeg::sim {

/// Truth at one instant (body = IMU frame, in the map frame).
struct TrueState {
  double t = 0.0;
  Eigen::Vector3d p_map = Eigen::Vector3d::Zero();       ///< position [m]
  Eigen::Quaterniond q_map_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_map = Eigen::Vector3d::Zero();       ///< velocity [m/s]
  Eigen::Vector3d a_map = Eigen::Vector3d::Zero();       ///< acceleration [m/s²], no gravity
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  ///< angular velocity in body [rad/s]
};

/// The true trajectory T_map_body(t): a split SO(3)×R³ cumulative cubic
/// B-spline, so pose, velocity, acceleration and angular velocity are exact
/// derivatives of one function (the IMU is simulated from them).
class TrueTrajectory {
 public:
  TrueTrajectory() = default;
  explicit TrueTrajectory(geometry::CubicBSpline spline) : spline_(std::move(spline)) {}

  double t_begin() const { return spline_.t_min(); }
  double t_end() const { return spline_.t_max(); }
  double duration() const { return t_end() - t_begin(); }
  /// Full state at t (clamped into [t_begin, t_end]).
  TrueState state(double t) const;
  /// Pose only (cheaper; for per-column LiDAR poses).
  Eigen::Isometry3d pose(double t) const;
  const geometry::CubicBSpline& spline() const { return spline_; }
  /// Poses at `rate_hz` from t_begin to t_end (for truth/trajectory.tum; map frame).
  sensors::Trajectory sample(double rate_hz) const;

 private:
  double clamp(double t) const;
  geometry::CubicBSpline spline_;
};

/// Dynamic and safety limits of the flight; the planner plans within the
/// plan_* values and the checks reject a trajectory exceeding the max_* ones.
struct FlightLimits {
  double min_height_agl_m = 2.0;    ///< lowest body height above the true ground [m]
  double max_height_agl_m = 40.0;   ///< highest [m]
  double max_speed_mps = 6.0;       ///< horizontal + vertical speed [m/s]
  double plan_accel_mps2 = 1.2;     ///< acceleration the speed profile and corners are planned with [m/s²]
  double max_accel_mps2 = 2.5;      ///< acceleration checked on the final trajectory [m/s²]
  double max_jerk_mps3 = 5.0;       ///< jerk checked on the final trajectory [m/s³]
  double max_climb_mps = 1.5;       ///< vertical speed [m/s]
  double max_yaw_rate_dps = 40.0;   ///< yaw rate [deg/s]
  double min_clearance_m = 2.0;     ///< no obstacle closer than this to the body centre [m]
  int retries = 4;                  ///< auto route breaking a speed/accel/jerk/clearance limit: flies it slower
  double retry_slowdown = 0.85;     ///< factor on cruise speed and plan_accel_mps2 per retry
};
template <class V>
void describe(V& v, FlightLimits& c) {
  v.field("min_height_agl_m", c.min_height_agl_m, "lowest height above the true ground [m]").range(0.5, 500.0);
  v.field("max_height_agl_m", c.max_height_agl_m, "highest height above the true ground [m]").range(0.5, 500.0);
  v.field("max_speed_mps", c.max_speed_mps, "largest speed [m/s]").range(0.1, 50.0);
  v.field("plan_accel_mps2", c.plan_accel_mps2,
          "acceleration used to plan the speed profile and corner radii [m/s^2]").range(0.05, 20.0);
  v.field("max_accel_mps2", c.max_accel_mps2, "largest acceleration of the final trajectory [m/s^2]")
      .range(0.05, 50.0);
  v.field("max_jerk_mps3", c.max_jerk_mps3, "largest jerk of the final trajectory [m/s^3]").range(0.05, 500.0);
  v.field("max_climb_mps", c.max_climb_mps, "largest vertical speed [m/s]").range(0.05, 20.0);
  v.field("max_yaw_rate_dps", c.max_yaw_rate_dps, "largest yaw rate [deg/s]").range(1.0, 720.0);
  v.field("min_clearance_m", c.min_clearance_m,
          "smallest distance from the body centre to any obstacle (buildings, trees, clutter) [m]")
      .range(0.2, 50.0);
  v.field("retries", c.retries,
          "auto route only: when the smoothed flight breaks a speed, acceleration, jerk or clearance limit, fly the same "
          "route slower up to this many times before giving up").range(0, 20);
  v.field("retry_slowdown", c.retry_slowdown, "factor on cruise_speed_mps and plan_accel_mps2 per retry")
      .range(0.3, 0.99);
}

/// How the route is chosen.
enum class RouteMode : unsigned char {
  kAuto = 0,       ///< planned loop through free space around the city centre
  kWaypoints = 1,  ///< the given waypoints, straight lines between them
};
constexpr auto enum_entries(RouteMode) {
  return std::array{std::pair{RouteMode::kAuto, "auto"}, std::pair{RouteMode::kWaypoints, "waypoints"}};
}

/// Waypoints as parallel lists (index i of each list is waypoint i), in the
/// map frame. Empty optional lists mean "default for every waypoint".
struct WaypointList {
  std::vector<double> x_m;            ///< map x [m]
  std::vector<double> y_m;            ///< map y [m]
  std::vector<double> height_agl_m;   ///< height above the true ground; empty = flight.height_agl_m
  std::vector<double> hover_s;        ///< hover time at the waypoint; empty = 0
};
template <class V>
void describe(V& v, WaypointList& c) {
  v.field("x_m", c.x_m, "waypoint x in the map frame [m] (map = world - origin)");
  v.field("y_m", c.y_m, "waypoint y in the map frame [m]");
  v.field("height_agl_m", c.height_agl_m, "height above the true ground per waypoint [m]; empty = height_agl_m")
      .range(0.0, 500.0);
  v.field("hover_s", c.hover_s, "hover time per waypoint [s]; empty = no hover").range(0.0, 3600.0);
}

struct FlightConfig {
  RouteMode route = RouteMode::kAuto;
  WaypointList waypoints;            ///< for route: waypoints
  double duration_s = 166.0;         ///< flight time [s] ([P] sequence 11-17-39: 166 s); auto route: laps until then
  double start_time_s = 0.0;         ///< time of the first pose on the dataset clock [s]
  double cruise_speed_mps = 3.0;     ///< speed on straight legs [m/s]
  double height_agl_m = 10.0;        ///< nominal height above the true ground [m]
  double height_variation_m = 3.0;   ///< auto: waypoint heights vary by up to ± this [m]
  double lap_height_step_m = 2.0;    ///< auto: each further lap flies this much higher [m]
  double loop_radius_fraction = 0.55;  ///< auto: loop anchors on an ellipse of this fraction of the half extent
  int loop_anchors = 6;              ///< auto: anchor points of the loop
  double hover_interval_s = 40.0;    ///< auto: hover roughly every this many seconds; 0 = never [s]
  double hover_s = 5.0;              ///< auto: hover duration [s]
  double hover_yaw_sweep_deg = 60.0; ///< yaw look-around during a hover (out and back) [deg]
  double yaw_pan_deg = 15.0;         ///< yaw swing about the track direction while flying [deg]
  double yaw_pan_period_s = 25.0;    ///< period of that swing [s]
  double corner_radius_m = 6.0;      ///< largest corner fillet radius [m]
  double plan_cell_m = 1.0;          ///< auto: grid cell of the route planner [m]
  double street_centre_weight = 2.0; ///< auto: planner cost for running close to obstacles (keeps to street centres)
  /// auto, with building footprints (cities read from files): loop anchors
  /// snap to free cells at most this far from a building, legs pay extra
  /// beyond it, so the loop maps buildings instead of crossing open fields
  /// (a real tile's densest square is mostly open ground) [m]; 0 = off.
  double max_building_distance_m = 15.0;
  double far_from_buildings_weight = 2.0;  ///< auto: extra cost per max_building_distance_m beyond it
  double clearance_margin_m = 2.0;   ///< auto: extra distance the route keeps beyond min_clearance_m (corner cuts) [m]
  double max_grade = 0.15;           ///< auto: largest height change per metre between route points
  double height_smoothing_m = 12.0;  ///< auto: height profile smoothed along the path over this length [m]
  double smoothing_window_s = 0.0;   ///< jerk smoothing window [s]; 0 = 4·plan_accel/max_jerk
  double knot_dt_s = 0.05;           ///< knot spacing of the true spline [s]
  double check_step_m = 0.25;        ///< clearance / height checks every this far along the path [m]
  FlightLimits limits;
};
template <class V>
void describe(V& v, FlightConfig& c) {
  v.field("route", c.route, "auto: loop planned through free space around the city; waypoints: the list below");
  v.section("waypoints", c.waypoints, "waypoints for route: waypoints (map frame, parallel lists)");
  v.field("duration_s", c.duration_s, "flight time [s] (auto: laps are flown until then)").range(1.0, 86400.0);
  v.field("start_time_s", c.start_time_s, "time of the first pose on the dataset clock [s]").range(0.0, 1e10);
  v.field("cruise_speed_mps", c.cruise_speed_mps, "speed on straight legs [m/s] (UAV survey: 1-6)")
      .range(0.1, 50.0);
  v.field("height_agl_m", c.height_agl_m, "nominal height above the true ground [m]").range(0.5, 500.0);
  v.field("height_variation_m", c.height_variation_m, "auto: random height change per waypoint, up to +- [m]")
      .range(0.0, 100.0);
  v.field("lap_height_step_m", c.lap_height_step_m, "auto: each further lap flies this much higher [m]")
      .range(-50.0, 50.0);
  v.field("loop_radius_fraction", c.loop_radius_fraction,
          "auto: loop anchors on an ellipse of this fraction of the city half extent").range(0.05, 0.95);
  v.field("loop_anchors", c.loop_anchors, "auto: number of loop anchor points").range(3, 64);
  v.field("hover_interval_s", c.hover_interval_s, "auto: hover about every this many seconds; 0 = never [s]")
      .range(0.0, 1e5);
  v.field("hover_s", c.hover_s, "auto: hover duration [s]").range(0.0, 3600.0);
  v.field("hover_yaw_sweep_deg", c.hover_yaw_sweep_deg, "yaw look-around during a hover (out and back) [deg]")
      .range(0.0, 180.0);
  v.field("yaw_pan_deg", c.yaw_pan_deg, "amplitude of the yaw swing about the track while flying [deg]")
      .range(0.0, 90.0);
  v.field("yaw_pan_period_s", c.yaw_pan_period_s, "period of the yaw swing [s]").range(1.0, 1e4);
  v.field("corner_radius_m", c.corner_radius_m, "largest corner fillet radius [m]").range(0.0, 500.0);
  v.field("plan_cell_m", c.plan_cell_m, "auto: route planner grid cell [m]").range(0.25, 20.0);
  v.field("street_centre_weight", c.street_centre_weight,
          "auto: extra planner cost near obstacles, keeps the route to street centres").range(0.0, 100.0);
  v.field("max_building_distance_m", c.max_building_distance_m,
          "auto, cities read from files: loop anchors at most this far from a building footprint, legs pay extra "
          "beyond it (the loop maps buildings, not open fields) [m]; 0 = off").range(0.0, 1000.0);
  v.field("far_from_buildings_weight", c.far_from_buildings_weight,
          "auto: extra planner cost per max_building_distance_m beyond max_building_distance_m").range(0.0, 100.0);
  v.field("clearance_margin_m", c.clearance_margin_m,
          "auto: distance the planned route keeps beyond min_clearance_m (corner fillets cut in) [m]")
      .range(0.0, 50.0);
  v.field("max_grade", c.max_grade,
          "auto: largest height change per metre of path between route points (short legs get small steps)")
      .range(0.0, 2.0);
  v.field("height_smoothing_m", c.height_smoothing_m,
          "auto: the height profile is smoothed along the path over this length (no vertical jerk at route "
          "points) [m]; 0 = off").range(0.0, 200.0);
  v.field("smoothing_window_s", c.smoothing_window_s,
          "jerk-limiting moving-average window [s]; 0 = 4 plan_accel / max_jerk").range(0.0, 60.0);
  v.field("knot_dt_s", c.knot_dt_s, "knot spacing of the true B-spline [s]").range(0.005, 1.0);
  v.field("check_step_m", c.check_step_m, "clearance/height checks every this far along the path [m]")
      .range(0.01, 10.0);
  v.section("limits", c.limits, "speed, acceleration, jerk, height and clearance limits");
}

/// What the planner and the checks need to know about the true world (map
/// frame). The simulator fills it from world.h / raycaster.h; tests can use
/// analytic functions.
struct FlightEnvironment {
  Eigen::AlignedBox2d bounds;  ///< area the flight must stay in (map frame)
  /// True ground height at (x, y) [m].
  std::function<double(double x, double y)> ground_z;
  /// Highest surface at (x, y) (roof, tree crown, car; the ground where
  /// there is nothing) [m].
  std::function<double(double x, double y)> top_z;
  /// Distance from p to the nearest obstacle surface if it is closer than
  /// `radius`, else `radius` [m].
  std::function<double(const Eigen::Vector3d& p, double radius)> clearance;
  /// Auto route: places the loop must pass (e.g. canyon streets), map frame.
  std::vector<Eigen::Vector2d> visit_points;
  /// Auto route: the area the loop is laid out in (map frame); empty = bounds.
  Eigen::AlignedBox2d loop_area;
  /// Auto route: the loop starts at the first visit point (in loop order), so
  /// a flight shorter than one lap still passes them.
  bool start_at_visit_points = false;
  /// Optional: the true world's static triangles (map frame, World::mesh).
  /// The auto planner also blocks every grid cell touched by a triangle that
  /// reaches above the lowest flight height minus min_clearance_m: thin
  /// obstacles that top_z, sampled at cell centres, misses (lamp posts and
  /// their arms, sign poles, gaps between tree-crown clumps, balcony slabs).
  const Mesh* obstacle_mesh = nullptr;
  /// Optional: outer rings of the buildings' footprints (map frame). When
  /// given, the auto loop keeps within FlightConfig::max_building_distance_m
  /// of them (the simulator gives them for cities read from files; a
  /// synthetic city's planned streets already run between buildings).
  std::vector<std::vector<Eigen::Vector2d>> building_footprints;
};

/// The route actually flown (before smoothing), for the summary and tests.
struct Route {
  std::vector<Eigen::Vector3d> points;  ///< x, y (map) and height above ground [m]
  std::vector<double> hover_s;          ///< per point
  std::vector<int> waypoint_index;      ///< per point: index into the configured waypoints, or -1
  std::size_t laps = 1;
};

struct TrajectoryCheck {
  double max_speed_mps = 0.0, max_accel_mps2 = 0.0, max_jerk_mps3 = 0.0, max_yaw_rate_dps = 0.0;
  double min_height_agl_m = 0.0, max_height_agl_m = 0.0;
  double min_clearance_m = 0.0;   ///< smallest clearance found (capped at limits.min_clearance_m·2)
  double path_length_m = 0.0;
};

struct GeneratedTrajectory {
  TrueTrajectory truth;
  Route route;
  TrajectoryCheck check;
};

/// Plans the route, builds the true trajectory and checks it. `source` names
/// the scenario in errors. Throws georeg::InputError for an impossible
/// flight: a waypoint inside an obstacle or below/above the height limits
/// (field "flight.waypoints" + index), a trajectory that passes closer than
/// min_clearance_m to an obstacle or leaves the height band (time, map
/// position and nearest waypoint named), no free space for an auto route.
GeneratedTrajectory generate_trajectory(const FlightConfig& config, const FlightEnvironment& env,
                                        std::uint64_t seed, const std::string& source);

/// Measures speed / acceleration / jerk / yaw rate of a trajectory and the
/// height and clearance along it (every config.check_step_m of path).
TrajectoryCheck check_trajectory(const TrueTrajectory& truth, const FlightConfig& config,
                                 const FlightEnvironment& env);

}  // namespace georeg::sim
