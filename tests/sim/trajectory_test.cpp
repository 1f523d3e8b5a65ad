// True trajectory generation: limits, clearance, hovers, revisits, yaw,
// rejection of impossible flights.
#include <gtest/gtest.h>

#include <cmath>

#include "flight_fixtures.h"
#include "georeg/common/error.h"
#include "georeg/sim/trajectory_generator.h"

namespace georeg::sim {
namespace {

using testing::grid_city;

FlightConfig city_flight() {
  FlightConfig c;
  c.duration_s = 150.0;
  c.height_agl_m = 8.0;
  c.height_variation_m = 2.0;
  c.hover_interval_s = 30.0;
  c.hover_s = 4.0;
  c.loop_radius_fraction = 0.6;
  c.plan_cell_m = 1.0;
  return c;
}

TEST(TrajectoryGenerator, AutoRouteRespectsEveryLimitAndKeepsClearOfBuildings) {
  const auto city = grid_city();
  const FlightConfig c = city_flight();
  const GeneratedTrajectory g = generate_trajectory(c, city.environment(), 1, "test");
  const TrajectoryCheck& k = g.check;
  EXPECT_NEAR(g.truth.duration(), c.duration_s, c.knot_dt_s + 1e-9);
  EXPECT_LE(k.max_speed_mps, c.limits.max_speed_mps);
  EXPECT_LE(k.max_accel_mps2, c.limits.max_accel_mps2);
  EXPECT_LE(k.max_jerk_mps3, c.limits.max_jerk_mps3);
  EXPECT_LE(k.max_yaw_rate_dps, c.limits.max_yaw_rate_dps * 1.05);
  EXPECT_GE(k.min_height_agl_m, c.limits.min_height_agl_m - 0.05);
  EXPECT_LE(k.max_height_agl_m, c.limits.max_height_agl_m);
  EXPECT_GE(k.min_clearance_m, c.limits.min_clearance_m);
  // Flying below the 20 m roofs: the route runs through the streets.
  EXPECT_LT(k.max_height_agl_m, 20.0 - c.limits.min_clearance_m);
  EXPECT_GT(k.path_length_m, 0.5 * c.cruise_speed_mps * c.duration_s);
  // Independent re-check of clearance against the boxes along the whole flight.
  for (double t = g.truth.t_begin(); t <= g.truth.t_end(); t += 0.1) {
    const Eigen::Vector3d p = g.truth.state(t).p_map;
    ASSERT_GE(city.clearance(p, 10.0), c.limits.min_clearance_m) << "t = " << t;
  }
}

TEST(TrajectoryGenerator, HoversTurnsAndRevisits) {
  const auto city = grid_city();
  FlightConfig c = city_flight();
  c.duration_s = 260.0;
  c.loop_radius_fraction = 0.3;  // short loop: several laps in 260 s
  const GeneratedTrajectory g = generate_trajectory(c, city.environment(), 2, "test");
  // Hover: a stretch of >= 2 s with speed below 5 cm/s.
  double still = 0.0, longest_still = 0.0, yaw_travel = 0.0, prev_yaw = 0.0;
  bool first = true;
  for (double t = g.truth.t_begin(); t <= g.truth.t_end(); t += 0.05) {
    const TrueState s = g.truth.state(t);
    still = s.v_map.norm() < 0.05 ? still + 0.05 : 0.0;
    longest_still = std::max(longest_still, still);
    const Eigen::Matrix3d R = s.q_map_body.toRotationMatrix();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    if (!first) yaw_travel += std::abs(std::remainder(yaw - prev_yaw, 2 * M_PI));
    prev_yaw = yaw;
    first = false;
  }
  EXPECT_GT(longest_still, 2.0);
  EXPECT_GT(yaw_travel, 2.0 * M_PI);  // at least one full turn of heading changes over the laps
  EXPECT_GE(g.route.laps, 2u);
  // A place visited early is visited again more than 60 s later (loop closure).
  const Eigen::Vector3d p0 = g.truth.state(g.truth.t_begin() + 20.0).p_map;
  double closest_later = 1e9;
  for (double t = g.truth.t_begin() + 80.0; t <= g.truth.t_end(); t += 0.1)
    closest_later = std::min(closest_later, (g.truth.state(t).p_map - p0).head<2>().norm());
  EXPECT_LT(closest_later, 3.0);
}

TEST(TrajectoryGenerator, LoopAreaAndStartAtTheVisitPoint) {
  // A tile larger than the flight: the loop is laid in its north-east part and
  // starts at the place to visit (the real-tile canyon route, route_focus.h).
  const auto city = grid_city();
  FlightConfig c = city_flight();
  c.duration_s = 60.0;
  c.loop_radius_fraction = 0.5;
  FlightEnvironment env = city.environment();
  env.loop_area = Eigen::AlignedBox2d(Eigen::Vector2d(100, 100), Eigen::Vector2d(200, 200));
  const Eigen::Vector2d visit(128.0, 156.0);  // street x in [120, 136], beside a block
  env.visit_points = {visit};
  env.start_at_visit_points = true;
  const GeneratedTrajectory g = generate_trajectory(c, env, 4, "test");
  ASSERT_FALSE(g.route.points.empty());
  EXPECT_LT((g.route.points.front().head<2>() - visit).norm(), 3.0);
  double within = 0.0, total = 0.0;
  const Eigen::AlignedBox2d near_area(Eigen::Vector2d(84, 84), Eigen::Vector2d(200, 200));
  for (double t = g.truth.t_begin(); t <= g.truth.t_end(); t += 0.5, total += 1.0)
    within += near_area.contains(g.truth.state(t).p_map.head<2>()) ? 1.0 : 0.0;
  EXPECT_GT(within / total, 0.95);
  // Without the start rule the loop starts at an anchor of the ellipse.
  env.start_at_visit_points = false;
  const GeneratedTrajectory h = generate_trajectory(c, env, 4, "test");
  EXPECT_GT((h.route.points.front().head<2>() - visit).norm(), 10.0);
}

TEST(TrajectoryGenerator, MultirotorTiltsIntoItsAcceleration) {
  const auto city = grid_city();
  const GeneratedTrajectory g = generate_trajectory(city_flight(), city.environment(), 3, "test");
  for (double t = g.truth.t_begin() + 1.0; t < g.truth.t_end(); t += 3.7) {
    const TrueState s = g.truth.state(t);
    const Eigen::Vector3d z_body = s.q_map_body * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d thrust = (s.a_map + Eigen::Vector3d(0, 0, 9.80665)).normalized();
    EXPECT_LT(std::acos(std::clamp(z_body.dot(thrust), -1.0, 1.0)), 0.02) << "t = " << t;
  }
}

TEST(TrajectoryGenerator, SameSeedSameTrajectoryOtherSeedOtherRoute) {
  const auto city = grid_city();
  FlightConfig c = city_flight();
  c.duration_s = 40.0;
  const auto a = generate_trajectory(c, city.environment(), 5, "test");
  const auto b = generate_trajectory(c, city.environment(), 5, "test");
  const auto d = generate_trajectory(c, city.environment(), 6, "test");
  ASSERT_EQ(a.truth.spline().num_knots(), b.truth.spline().num_knots());
  for (std::size_t k = 0; k < a.truth.spline().num_knots(); ++k)
    for (int i = 0; i < geometry::kKnotSize; ++i)
      ASSERT_EQ(a.truth.spline().knot_data(k)[i], b.truth.spline().knot_data(k)[i]);
  EXPECT_GT((a.truth.state(20.0).p_map - d.truth.state(20.0).p_map).norm(), 1.0);
}

TEST(TrajectoryGenerator, WaypointsAreFlownWithHoverAndEndAtRest) {
  const auto city = grid_city();
  FlightConfig c;
  c.route = RouteMode::kWaypoints;
  // Along the street y = 12 (between the border and the first block row), then up the street x = 72.
  c.waypoints.x_m = {10.0, 72.0, 72.0};
  c.waypoints.y_m = {12.0, 12.0, 120.0};
  c.waypoints.height_agl_m = {6.0, 8.0, 10.0};
  c.waypoints.hover_s = {0.0, 5.0, 0.0};
  c.duration_s = 1000.0;
  const auto g = generate_trajectory(c, city.environment(), 1, "wp.yaml");
  EXPECT_LT(g.truth.duration(), 200.0);  // ends after the last waypoint, not at duration_s
  const TrueState end = g.truth.state(g.truth.t_end());
  EXPECT_LT(end.v_map.norm(), 0.05);
  EXPECT_NEAR(end.p_map.x(), 72.0, 0.3);
  EXPECT_NEAR(end.p_map.y(), 120.0, 0.3);
  EXPECT_NEAR(end.p_map.z(), 10.0, 0.3);
  const TrueState start = g.truth.state(g.truth.t_begin());
  EXPECT_NEAR((start.p_map - Eigen::Vector3d(10, 12, 6)).norm(), 0.0, 0.3);
  // It stops at the corner waypoint.
  double closest = 1e9, slowest = 1e9;
  for (double t = g.truth.t_begin(); t <= g.truth.t_end(); t += 0.05) {
    const TrueState s = g.truth.state(t);
    const double d = (s.p_map.head<2>() - Eigen::Vector2d(72, 12)).norm();
    if (d < closest) {
      closest = d;
      slowest = s.v_map.norm();
    }
  }
  EXPECT_LT(closest, 0.3);
  EXPECT_LT(slowest, 0.05);
}

TEST(TrajectoryGenerator, StraightLegThroughABuildingIsRejectedWithTimeAndWaypoint) {
  const auto city = grid_city();
  FlightConfig c;
  c.route = RouteMode::kWaypoints;
  // From street to street straight across the first block (24..64 x 24..64, 20 m tall) at 8 m.
  c.waypoints.x_m = {44.0, 44.0};
  c.waypoints.y_m = {12.0, 76.0};
  c.height_agl_m = 8.0;
  try {
    generate_trajectory(c, city.environment(), 1, "bad.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_EQ(e.source(), "bad.yaml");
    EXPECT_NE(w.find("t = "), std::string::npos) << w;
    EXPECT_NE(w.find("after waypoint 0"), std::string::npos) << w;
    EXPECT_NE(w.find("obstacle"), std::string::npos) << w;
  }
}

TEST(TrajectoryGenerator, WaypointInsideABuildingNamesItsIndex) {
  const auto city = grid_city();
  FlightConfig c;
  c.route = RouteMode::kWaypoints;
  c.waypoints.x_m = {10.0, 44.0, 90.0};
  c.waypoints.y_m = {12.0, 44.0, 12.0};
  try {
    generate_trajectory(c, city.environment(), 1, "bad.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), InputError::field("flight.waypoints[1]")) << e.what();
    EXPECT_NE(std::string(e.what()).find("inside an obstacle"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryGenerator, WaypointHeightOutsideTheLimitsNamesTheField) {
  const auto city = grid_city();
  FlightConfig c;
  c.route = RouteMode::kWaypoints;
  c.waypoints.x_m = {10.0, 90.0};
  c.waypoints.y_m = {12.0, 12.0};
  c.waypoints.height_agl_m = {6.0, 60.0};
  try {
    generate_trajectory(c, city.environment(), 1, "bad.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), InputError::field("flight.waypoints.height_agl_m[1]")) << e.what();
  }
}

TEST(TrajectoryGenerator, NoFreeSpaceIsAnError) {
  testing::BoxCity city;
  city.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(60, 60));
  city.boxes.emplace_back(Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(70, 70, 30));  // one roof over everything
  FlightConfig c = city_flight();
  EXPECT_THROW(generate_trajectory(c, city.environment(), 1, "x"), InputError);
}

TEST(TrajectoryGenerator, SampledTruthIsAtTheRequestedRate) {
  const auto city = grid_city();
  FlightConfig c = city_flight();
  c.duration_s = 10.0;
  const auto g = generate_trajectory(c, city.environment(), 1, "test");
  const sensors::Trajectory tum = g.truth.sample(200.0);
  ASSERT_EQ(tum.size(), 2001u);
  EXPECT_DOUBLE_EQ(tum[1].t - tum[0].t, 1.0 / 200.0);
  EXPECT_NEAR((tum[1000].p - g.truth.state(tum[1000].t).p_map).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace georeg::sim

namespace georeg::sim {
namespace {

// Height changes and terrain following add acceleration after the smoothing:
// a route planned right at the limit breaks it, and the generator flies the
// same route slower instead of failing (retries = 0 shows the failure).
TEST(TrajectoryGenerator, AutoRouteOverADynamicsLimitIsFlownSlower) {
  const auto city = testing::grid_city();
  FlightConfig c = city_flight();
  c.duration_s = 60.0;
  c.cruise_speed_mps = 6.0;
  c.height_variation_m = 4.0;
  c.limits.plan_accel_mps2 = c.limits.max_accel_mps2;
  c.limits.retries = 0;
  EXPECT_THROW(generate_trajectory(c, city.environment(), 1, "test"), InputError);
  c.limits.retries = FlightLimits{}.retries;
  const GeneratedTrajectory g = generate_trajectory(c, city.environment(), 1, "test");
  EXPECT_LE(g.check.max_accel_mps2, c.limits.max_accel_mps2);
  EXPECT_LE(g.check.max_jerk_mps3, c.limits.max_jerk_mps3);
  EXPECT_LE(g.check.max_speed_mps, c.limits.max_speed_mps);
  EXPECT_NEAR(g.truth.duration(), c.duration_s, c.knot_dt_s + 1e-9);
}


// Open terrain (a forest site flown above the crowns): every chord of the
// planned loop is free, which once collapsed the loop to its start point.
TEST(TrajectoryGenerator, AutoLoopOverOpenTerrainKeepsItsAnchors) {
  FlightEnvironment env;
  env.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(300.0, 300.0));
  env.ground_z = [](double, double) { return 0.0; };
  env.top_z = [](double, double) { return 0.0; };
  FlightConfig c = city_flight();
  c.duration_s = 60.0;
  c.height_agl_m = 28.0;
  const GeneratedTrajectory g = generate_trajectory(c, env, 1, "test");
  ASSERT_GE(g.route.points.size(), 3u);
  // A real loop around the centre, not a shuttle along one line.
  double r_min = 1e9, r_max = 0.0;
  for (const auto& p : g.route.points) {
    const double r = (p.head<2>() - env.bounds.center()).norm();
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  EXPECT_GT(r_min, 0.2 * 0.5 * 300.0 * c.loop_radius_fraction);
  EXPECT_GT(g.check.path_length_m, 0.5 * c.cruise_speed_mps * c.duration_s);
}


// A real tile's densest square is mostly open ground: with the buildings'
// footprints the loop maps the buildings instead of crossing the fields.
TEST(TrajectoryGenerator, AutoLoopWithFootprintsKeepsToTheBuildings) {
  testing::BoxCity city;
  city.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(300.0, 300.0));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const double x0 = 40.0 + i * 45.0, y0 = 40.0 + j * 45.0;
      city.boxes.emplace_back(Eigen::Vector3d(x0, y0, 0.0), Eigen::Vector3d(x0 + 25.0, y0 + 25.0, 10.0));
    }
  FlightConfig c = city_flight();
  c.duration_s = 120.0;
  c.height_agl_m = 8.0;
  c.hover_interval_s = 0.0;
  const auto building_distance = [&](const Eigen::Vector2d& p) {
    double d = 1e9;
    for (const auto& b : city.boxes)
      d = std::min(d, std::sqrt(Eigen::AlignedBox2d(b.min().head<2>(), b.max().head<2>()).squaredExteriorDistance(p)));
    return d;
  };
  // Share of the flown path (sampled every second) farther than 2 D from every building.
  const auto far_share = [&](const GeneratedTrajectory& g) {
    int far = 0, n = 0;
    for (double t = g.truth.t_begin(); t <= g.truth.t_end(); t += 1.0, ++n)
      if (building_distance(g.truth.pose(t).translation().head<2>()) > 2.0 * c.max_building_distance_m) ++far;
    return static_cast<double>(far) / std::max(1, n);
  };
  FlightEnvironment env = city.environment();
  const GeneratedTrajectory open = generate_trajectory(c, env, 1, "test");
  for (const auto& b : city.boxes)
    env.building_footprints.push_back({b.min().head<2>(), Eigen::Vector2d(b.max().x(), b.min().y()),
                                       b.max().head<2>(), Eigen::Vector2d(b.min().x(), b.max().y())});
  const GeneratedTrajectory near = generate_trajectory(c, env, 1, "test");
  EXPECT_GT(far_share(open), 0.5);   // the ellipse around the area's centre: mostly over the fields
  EXPECT_LT(far_share(near), 0.05);  // with footprints: among the buildings
  EXPECT_GT(near.check.min_clearance_m, c.limits.min_clearance_m - 1e-6);
  c.max_building_distance_m = 0.0;  // off: the same loop as without footprints
  const GeneratedTrajectory off = generate_trajectory(c, env, 1, "test");
  EXPECT_EQ(off.route.points.size(), open.route.points.size());
}

// A lamp post: a 0.1 m square pole of 9 m whose footprint falls between the
// planner's cell centres, so top_z never sees it; the clearance function and
// the world mesh do.
struct LampPost {
  Eigen::Vector2d xy;
  double half = 0.05, height = 9.0;
  Mesh mesh() const {
    Mesh m;
    const auto v = [&](double dx, double dy, double z) {
      return Eigen::Vector3f(static_cast<float>(xy.x() + dx), static_cast<float>(xy.y() + dy), static_cast<float>(z));
    };
    const double h = half;
    const double c[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
    for (int k = 0; k < 4; ++k) {
      const auto* a = c[k];
      const auto* b = c[(k + 1) % 4];
      m.add_quad(v(a[0], a[1], 0.0), v(b[0], b[1], 0.0), v(b[0], b[1], height), v(a[0], a[1], height),
                 sensors::Label::kOther);
    }
    return m;
  }
  double distance(const Eigen::Vector3d& p) const {
    const Eigen::AlignedBox3d box(Eigen::Vector3d(xy.x() - half, xy.y() - half, 0.0),
                                  Eigen::Vector3d(xy.x() + half, xy.y() + half, height));
    return std::sqrt(box.squaredExteriorDistance(p));
  }
};

TEST(TrajectoryGenerator, ThinObstaclesOfTheWorldMeshAreAvoided) {
  FlightEnvironment env;
  env.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(300.0, 300.0));
  env.ground_z = [](double, double) { return 0.0; };
  env.top_z = [](double, double) { return 0.0; };
  FlightConfig c = city_flight();
  c.duration_s = 40.0;
  c.hover_interval_s = 0.0;
  // Where the open-terrain route goes, a post stands in the middle of its first leg,
  // off the cell centres of the planner grid.
  const GeneratedTrajectory free_flight = generate_trajectory(c, env, 3, "test");
  ASSERT_GE(free_flight.route.points.size(), 3u);
  LampPost post;
  post.xy = 0.5 * (free_flight.route.points[0].head<2>() + free_flight.route.points[1].head<2>());
  post.xy = (post.xy / c.plan_cell_m).array().floor().matrix() * c.plan_cell_m + Eigen::Vector2d(0.02, 0.03);
  env.clearance = [&post](const Eigen::Vector3d& p, double r) { return std::min(r, post.distance(p)); };
  // Seen only through the clearance check: the same route hits it.
  EXPECT_THROW(generate_trajectory(c, env, 3, "test"), InputError);
  // Through the world mesh the planner blocks its cell and keeps clear.
  const Mesh mesh = post.mesh();
  env.obstacle_mesh = &mesh;
  const GeneratedTrajectory g = generate_trajectory(c, env, 3, "test");
  EXPECT_GE(g.check.min_clearance_m, c.limits.min_clearance_m);
  for (double t = g.truth.t_begin(); t <= g.truth.t_end(); t += 0.05)
    ASSERT_GE(post.distance(g.truth.state(t).p_map), c.limits.min_clearance_m) << "t = " << t;
}

// Random heights per route point on short legs once made steep climbs that
// reverse at the next point: vertical acceleration and jerk beyond the limits
// however slowly the route was flown. The grade limit and the smoothing along
// the path keep the limits without retries.
TEST(TrajectoryGenerator, HeightChangesOnShortLegsStayWithinTheLimits) {
  const auto city = grid_city();
  FlightConfig c = city_flight();
  c.duration_s = 100.0;
  c.height_variation_m = 5.0;
  c.loop_anchors = 24;  // many short legs
  c.limits.retries = 0;
  FlightConfig unsmoothed = c;
  unsmoothed.max_grade = 2.0;
  unsmoothed.height_smoothing_m = 0.0;
  EXPECT_THROW(generate_trajectory(unsmoothed, city.environment(), 2, "test"), InputError);
  const GeneratedTrajectory g = generate_trajectory(c, city.environment(), 2, "test");
  EXPECT_LE(g.check.max_accel_mps2, c.limits.max_accel_mps2);
  EXPECT_LE(g.check.max_jerk_mps3, c.limits.max_jerk_mps3);
  // The heights still vary (not flattened to one level).
  EXPECT_GT(g.check.max_height_agl_m - g.check.min_height_agl_m, 2.0);
}

}  // namespace
}  // namespace georeg::sim
