#include "georeg/georef/refine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "georeg/io/refined_gnss.h"
#include "synthetic_scene.h"

using namespace georeg;
using Eigen::Vector3d;

namespace {

// One local map flown through a box scene, with the odom frame rotated and
// shifted against the map frame, GNSS off by (6.5, -5, +3) m and exact attitude.
struct Flight {
  surfel::SurfelMap model{surfel::SurfelMapConfig{}};
  model::HeightMap hmap;
  odometry::LocalMap W;
  georef::RefineInputs inputs;
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_map_body_ref = Eigen::Isometry3d::Identity();
  Vector3d origin{500000.0, 5600000.0, 100.0};
  Vector3d gnss_error{6.5, -5.0, 3.0};
};

const Flight& flight() {
  static const Flight f = [] {
    Flight f;
    test::Scene s;
    s.boxes = {{8, 16, -10, 4, 10}, {-18, -9, 5, 15, 14}, {-6, 2, -20, -12, 7}};
    for (const auto& p : s.samples(0.15)) f.model.add(p);
    f.model.finalize();
    f.hmap = test::rasterize(s);
    f.T_map_odom.linear() = georef::rot_z(20.0 * M_PI / 180.0);
    f.T_map_odom.translation() = Vector3d(3.0, -2.0, 0.5);
    const Eigen::Isometry3d T_odom_map = f.T_map_odom.inverse();
    std::mt19937 rng(7);
    f.W.surfels = surfel::SurfelMap(surfel::SurfelMapConfig{});
    Vector3d sum = Vector3d::Zero();
    std::size_t n = 0;
    const std::vector<Vector3d> origins = {{-4, 0, 6}, {0, 1, 6}, {4, 0, 6}};
    for (std::size_t k = 0; k < origins.size(); ++k) {
      Eigen::Isometry3d T_map_body = Eigen::Isometry3d::Identity();
      T_map_body.linear() = georef::rot_z(0.3 + 0.05 * double(k));
      T_map_body.translation() = origins[k];
      odometry::LocalMapScan scan;
      scan.index = k;
      scan.stamp = 9.5 + 0.5 * double(k);
      scan.T_odom_body = T_odom_map * T_map_body;
      scan.origin_odom = T_odom_map * origins[k];
      for (const auto& p : test::cast_scan(s, origins[k], rng)) {
        const Eigen::Vector3f q = (T_odom_map * p).cast<float>();
        scan.points_odom.push_back(q);
        if (p.z() < 0.1) f.W.ground_points_odom.push_back(q);
        f.W.surfels.add(q.cast<double>());
        sum += q.cast<double>();
        ++n;
      }
      if (k == 1) {
        f.W.t_ref = scan.stamp;
        f.W.ref_scan_index = k;
        f.W.T_odom_body_ref = scan.T_odom_body;
        f.T_map_body_ref = T_map_body;
      }
      f.W.scans.push_back(std::move(scan));
    }
    f.W.surfels.finalize();
    f.W.center_odom = sum / double(n);
    f.W.t_begin = 9.5;
    f.W.t_end = 10.5;
    f.inputs.model_surfels = &f.model;
    f.inputs.height_map = &f.hmap;
    f.inputs.origin = f.origin;
    // GNSS at 10 Hz around t_ref: truth + a constant error (body position, map frame).
    for (double t = 8.0; t <= 12.0 + 1e-9; t += 0.1)
      f.inputs.fixes.push_back({t, f.T_map_body_ref.translation() + f.gnss_error, Vector3d::Ones()});
    for (double t = 8.0; t <= 12.0 + 1e-9; t += 0.02)
      f.inputs.attitude.push_back({t, Eigen::Quaterniond(f.T_map_body_ref.linear())});
    return f;
  }();
  return f;
}

Vector3d truth_world(const Flight& f) { return f.T_map_body_ref.translation() + f.origin; }

// The true T_map_odom shifted by 5 cm, as the odometry would carry it from an
// earlier accepted local map.
Eigen::Isometry3d track_near_truth(const Flight& f) {
  Eigen::Isometry3d T_track = f.T_map_odom;
  T_track.translation() += Vector3d(0.05, -0.03, 0.0);
  return T_track;
}

TEST(Refine, RecoversGnssOffsetAndHeightAndAccepts) {
  const Flight& f = flight();
  georef::RefineConfig cfg;
  const auto r = georef::refine_local_map(f.W, f.inputs, cfg, /*debug=*/true);
  ASSERT_TRUE(r.row.accepted) << r.row.reason;
  EXPECT_TRUE(r.searched);
  EXPECT_TRUE(r.height_from_model);  // ground points on the height map
  // Initial height from the model: the 3 m GNSS height error is gone before the search.
  EXPECT_NEAR(r.T_map_body_init.translation().z(), f.T_map_body_ref.translation().z(), 0.1);
  // Initial horizontal position = GNSS (the error is still there).
  EXPECT_NEAR((r.T_map_body_init.translation() - f.T_map_body_ref.translation()).head<2>().norm(),
              f.gnss_error.head<2>().norm(), 1e-6);
  EXPECT_LT((r.row.p_world - truth_world(f)).norm(), 0.25);
  const Eigen::Matrix3d dR = r.T_map_odom.linear().transpose() * f.T_map_odom.linear();
  std::printf("refined T_map_odom: rotation error %.2f deg (yaw %.2f deg), translation error %.3f m\n",
              Eigen::AngleAxisd(dR).angle() * 180.0 / M_PI, georef::yaw_of(dR) * 180.0 / M_PI,
              (r.T_map_odom.translation() - f.T_map_odom.translation()).norm());
  // The grid search fixes the yaw; the tilt is the registration's precision on
  // this sparse ray-marched toy scan (2.4 deg here, tests/surfel test it properly).
  EXPECT_LT(std::abs(georef::yaw_of(dR)), 1.0 * M_PI / 180.0);
  EXPECT_LT(r.row.q_world_body.angularDistance(Eigen::Quaterniond(f.T_map_body_ref.linear())), 3.0 * M_PI / 180.0);
  EXPECT_EQ(r.row.t, f.W.t_ref);
  EXPECT_EQ(r.row.n_hypotheses, 49);  // R = 8 m, s = 2 m
  EXPECT_GT(r.row.score, cfg.acceptance.gamma);
  EXPECT_LT(r.row.kappa_local, cfg.acceptance.tau);
  EXPECT_LT(r.row.kappa_model, cfg.acceptance.tau);
  EXPECT_TRUE(r.row.reason.empty());
  // Debug records: one per distinct hypothesis, best first, with its own kappa.
  ASSERT_EQ(r.hypotheses.size(), r.n_unique);
  ASSERT_GT(r.hypotheses.size(), 1u);
  EXPECT_TRUE(r.hypotheses[0].best && r.hypotheses[0].accepted);
  // The record is the minimum; the row carries it after the polish (grid_search.h).
  EXPECT_LE((r.hypotheses[0].p_world - r.row.p_world).norm(), cfg.grid.polish_max_shift_m);
  for (std::size_t i = 1; i < r.hypotheses.size(); ++i) {
    EXPECT_FALSE(r.hypotheses[i].best);
    EXPECT_LE(r.hypotheses[i].s_W, r.hypotheses[0].s_W);
    EXPECT_GT(r.hypotheses[i].kappa_local, 0.0);
  }
  // The row survives refined_gnss.csv bit-exactly.
  std::stringstream io_buf;
  io::write_refined_gnss(io_buf, {r.row});
  const auto back = io::read_refined_gnss(io_buf, "refined_gnss.csv");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].p_world, r.row.p_world);
  EXPECT_TRUE(back[0].accepted);
}

TEST(Refine, TrackedPoseFindsTheMapWhereGnssIsBeyondTheRadius) {
  // GNSS 20 m off (beyond R = 8 m): the grid alone does not reach the truth;
  // the pose tracked from an earlier accepted local map (here: the true
  // T_map_odom shifted by 5 cm, as the odometry would carry it) does.
  Flight f = flight();
  for (auto& fix : f.inputs.fixes) fix.p = f.T_map_body_ref.translation() + Vector3d(20.0, -3.0, 3.0);
  georef::RefineConfig cfg;
  const auto alone = georef::refine_local_map(f.W, f.inputs, cfg, false);
  EXPECT_FALSE(alone.position_tracked);
  EXPECT_FALSE(alone.row.accepted && (alone.row.p_world - truth_world(f)).norm() < 0.5) << alone.row.reason;
  const Eigen::Isometry3d T_track = track_near_truth(f);
  f.inputs.tracked_map_odom = std::pair{f.W.t_ref - 30.0, T_track};
  const auto tracked = georef::refine_local_map(f.W, f.inputs, cfg, false);
  EXPECT_TRUE(tracked.position_tracked);
  EXPECT_EQ(tracked.row.n_hypotheses, 50);  // the grid's 49 + the tracked one
  ASSERT_TRUE(tracked.row.accepted) << tracked.row.reason;
  EXPECT_LT((tracked.row.p_world - truth_world(f)).norm(), 0.25);
  EXPECT_FALSE(tracked.accepted_by_track);  // s_W > gamma on its own
  // Above gamma only through the track: accepted when the best pose agrees
  // with the tracked one, not when the track points elsewhere.
  georef::RefineConfig strict = cfg;
  strict.acceptance.gamma = 0.999;
  strict.tracked_gamma = 0.5;
  const auto by_track = georef::refine_local_map(f.W, f.inputs, strict, false);
  EXPECT_TRUE(by_track.row.accepted && by_track.accepted_by_track) << by_track.row.reason;
  strict.tracked_agreement_m = 0.0;
  const auto disagree = georef::refine_local_map(f.W, f.inputs, strict, false);
  EXPECT_FALSE(disagree.row.accepted);
  EXPECT_NE(disagree.row.reason.find("implausible"), std::string::npos) << disagree.row.reason;
  // Too old (tracked_max_age_s) or switched off: not used.
  f.inputs.tracked_map_odom = std::pair{f.W.t_ref - cfg.tracked_max_age_s - 1.0, T_track};
  EXPECT_FALSE(georef::refine_local_map(f.W, f.inputs, cfg, false).position_tracked);
  f.inputs.tracked_map_odom = std::pair{f.W.t_ref - 30.0, T_track};
  cfg.track_position = false;
  EXPECT_FALSE(georef::refine_local_map(f.W, f.inputs, cfg, false).position_tracked);
}

TEST(Refine, KappaAboveTauIsAcceptedOnlyWhenTheBestPoseAgreesWithTheTrack) {
  // RefineConfig::tracked_tau: a map whose κ is above τ but below tracked_tau
  // is accepted only when its best pose agrees with the pose tracked from an
  // earlier accepted map. Here τ is set below this box scene's κ (~20-30).
  Flight f = flight();
  georef::RefineConfig cfg;
  cfg.acceptance.tau = 2.0;
  cfg.tracked_tau = 1000.0;
  const auto alone = georef::refine_local_map(f.W, f.inputs, cfg, false);
  ASSERT_TRUE(alone.searched);
  EXPECT_FALSE(alone.row.accepted);
  EXPECT_NE(alone.row.reason.find("slippage"), std::string::npos) << alone.row.reason;
  const Eigen::Isometry3d T_track = track_near_truth(f);
  f.inputs.tracked_map_odom = std::pair{f.W.t_ref - 30.0, T_track};
  const auto agree = georef::refine_local_map(f.W, f.inputs, cfg, false);
  ASSERT_TRUE(agree.row.accepted) << agree.row.reason;
  EXPECT_TRUE(agree.accepted_by_track);
  EXPECT_GT(std::max(agree.row.kappa_local, agree.row.kappa_model), cfg.acceptance.tau);
  EXPECT_LT((agree.row.p_world - truth_world(f)).norm(), 0.25);
  // Not when the track points elsewhere, nor above tracked_tau.
  georef::RefineConfig far = cfg;
  far.tracked_agreement_m = 0.0;
  EXPECT_FALSE(georef::refine_local_map(f.W, f.inputs, far, false).row.accepted);
  georef::RefineConfig low = cfg;
  low.tracked_tau = cfg.acceptance.tau;
  EXPECT_FALSE(georef::refine_local_map(f.W, f.inputs, low, false).row.accepted);
}

TEST(Refine, GrossGnssOutlierSearchesAroundTheTrackedPose) {
  // GNSS 500 m off puts the local map outside the model: rejected as such
  // without a track, searched around the tracked pose with one.
  Flight f = flight();
  for (auto& fix : f.inputs.fixes) fix.p = f.T_map_body_ref.translation() + Vector3d(500.0, 200.0, 3.0);
  georef::RefineConfig cfg;
  const auto alone = georef::refine_local_map(f.W, f.inputs, cfg, false);
  EXPECT_FALSE(alone.row.accepted);
  EXPECT_NE(alone.row.reason.find("outside the model"), std::string::npos) << alone.row.reason;
  const Eigen::Isometry3d T_track = track_near_truth(f);
  f.inputs.tracked_map_odom = std::pair{f.W.t_ref - 10.0, T_track};
  const auto tracked = georef::refine_local_map(f.W, f.inputs, cfg, false);
  EXPECT_TRUE(tracked.initial_from_track);
  EXPECT_EQ(tracked.row.n_hypotheses, 49);  // the grid around the tracked pose
  EXPECT_LT((tracked.T_map_body_init.translation() - f.T_map_body_ref.translation()).norm(), 0.1);
  // The search from the tracked pose alone (R = 0): accepted at the truth. (With
  // the full grid this sparse toy scene has other minima, and which one scores
  // best differs between compilers: the clang ASan build picked one with
  // kappa 7e4, GCC the truth.)
  cfg.grid.radius_m = 0.0;
  const auto alone_track = georef::refine_local_map(f.W, f.inputs, cfg, false);
  EXPECT_TRUE(alone_track.initial_from_track);
  EXPECT_EQ(alone_track.row.n_hypotheses, 1);
  ASSERT_TRUE(alone_track.row.accepted) << alone_track.row.reason;
  EXPECT_LT((alone_track.row.p_world - truth_world(f)).norm(), 0.25);
}

TEST(Refine, GnssDropOutSearchesAroundTheTrackedPose) {
  // No fix within the interpolation window: rejected with the reason without
  // a track; with a fresh tracked pose the search is centred on it.
  Flight f = flight();
  f.inputs.fixes.clear();
  georef::RefineConfig cfg;
  cfg.grid.radius_m = 0.0;  // the search from the initial pose alone (see the test above)
  const auto alone = georef::refine_local_map(f.W, f.inputs, cfg, false);
  EXPECT_FALSE(alone.row.accepted);
  EXPECT_NE(alone.row.reason.find("no GNSS"), std::string::npos) << alone.row.reason;
  Eigen::Isometry3d T_track = f.T_map_odom;
  T_track.translation() += Vector3d(0.05, -0.03, 0.02);
  f.inputs.tracked_map_odom = std::pair{f.W.t_ref - 10.0, T_track};
  const auto tracked = georef::refine_local_map(f.W, f.inputs, cfg, false);
  EXPECT_TRUE(tracked.initial_from_track);
  EXPECT_FALSE(tracked.height_from_model);  // the tracked height is kept
  EXPECT_LT(((T_track * f.W.T_odom_body_ref).translation() - tracked.T_map_body_init.translation()).norm(), 1e-9);
  ASSERT_TRUE(tracked.row.accepted) << tracked.row.reason;
  EXPECT_LT((tracked.row.p_world - truth_world(f)).norm(), 0.25);
  // A track older than tracked_max_age_s does not count: rejected again.
  f.inputs.tracked_map_odom = std::pair{f.W.t_ref - cfg.tracked_max_age_s - 1.0, T_track};
  const auto stale = georef::refine_local_map(f.W, f.inputs, cfg, false);
  EXPECT_FALSE(stale.row.accepted);
  EXPECT_NE(stale.row.reason.find("no GNSS"), std::string::npos) << stale.row.reason;
}

TEST(Refine, GnssHeightWhenConfigured) {
  const Flight& f = flight();
  georef::RefineConfig cfg;
  cfg.initial_pose.height_source = georef::HeightSource::kGnss;
  cfg.grid.radius_m = 0.0;  // one hypothesis: only the initial pose matters here
  const auto r = georef::refine_local_map(f.W, f.inputs, cfg);
  EXPECT_FALSE(r.height_from_model);
  EXPECT_NEAR(r.T_map_body_init.translation().z(), f.T_map_body_ref.translation().z() + f.gnss_error.z(), 1e-6);
  EXPECT_EQ(r.row.n_hypotheses, 1);
}

TEST(Refine, WithoutMagnetometerSearchesYawThenTracksIt) {
  const Flight& f = flight();
  georef::RefineInputs in = f.inputs;
  in.has_magnetometer = false;  // the attitude's yaw is arbitrary: here 90 deg off
  for (auto& a : in.attitude) a.q_enu_body = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()) * a.q_enu_body;
  georef::RefineConfig cfg;
  cfg.grid.step_m = 4.0;
  cfg.grid.yaw_step_deg = 90.0;  // yaw offsets -180, -90, 0, 90
  const auto r = georef::refine_local_map(f.W, in, cfg);
  ASSERT_TRUE(r.row.accepted) << r.row.reason;
  EXPECT_EQ(r.row.n_hypotheses, 4 * 13);
  EXPECT_FALSE(r.yaw_tracked);
  EXPECT_LT((r.row.p_world - truth_world(f)).norm(), 0.25);
  EXPECT_NEAR(georef::yaw_of(r.T_map_odom.linear()), georef::yaw_of(f.T_map_odom.linear()), 2.0 * M_PI / 180.0);
  // With the magnetometer flag the 90 deg yaw error is not searched: rejected.
  in.has_magnetometer = true;
  EXPECT_FALSE(georef::refine_local_map(f.W, in, cfg).row.accepted);
  // Tracked yaw from an accepted local map: no yaw offsets any more, accepted again.
  in.has_magnetometer = false;
  in.tracked_yaw_map_odom = georef::yaw_of(r.T_map_odom.linear());
  const auto t = georef::refine_local_map(f.W, in, cfg);
  EXPECT_TRUE(t.yaw_tracked);
  EXPECT_EQ(t.row.n_hypotheses, 13);
  ASSERT_TRUE(t.row.accepted) << t.row.reason;
  EXPECT_LT((t.row.p_world - truth_world(f)).norm(), 0.25);
}

void expect_rejected_without_pose(const georef::LocalMapRefinement& r, const std::string& reason_part) {
  EXPECT_FALSE(r.row.accepted);
  EXPECT_FALSE(r.searched);
  EXPECT_NE(r.row.reason.find(reason_part), std::string::npos) << r.row.reason;
  EXPECT_TRUE(std::isnan(r.row.p_world.x()));  // never a fabricated pose
  EXPECT_EQ(r.row.n_hypotheses, 0);
}

TEST(Refine, NoGnssInWindowIsRejectedWithReason) {
  const Flight& f = flight();
  georef::RefineInputs in = f.inputs;
  in.fixes.clear();
  expect_rejected_without_pose(georef::refine_local_map(f.W, in, {}), "no GNSS");
  // A drop-out around t_ref: fixes only until 5 s before it.
  for (double t = 0.0; t < f.W.t_ref - 5.0; t += 0.1) in.fixes.push_back({t, Vector3d::Zero(), Vector3d::Ones()});
  expect_rejected_without_pose(georef::refine_local_map(f.W, in, {}), "no GNSS");
}

TEST(Refine, NoAttitudeIsRejectedWithReason) {
  const Flight& f = flight();
  georef::RefineInputs in = f.inputs;
  in.attitude.clear();
  expect_rejected_without_pose(georef::refine_local_map(f.W, in, {}), "no attitude");
}

TEST(Refine, LocalMapOutsideTheModelIsRejectedWithReason) {
  const Flight& f = flight();
  georef::RefineInputs in = f.inputs;
  for (auto& fix : in.fixes) fix.p.x() += 1000.0;  // GNSS outlier: 1 km off the model
  expect_rejected_without_pose(georef::refine_local_map(f.W, in, {}), "outside the model");
}

TEST(Refine, EmptyFilteredMapIsRejectedWithReason) {
  const Flight& f = flight();
  odometry::LocalMap empty;
  empty.t_ref = f.W.t_ref;
  empty.surfels = surfel::SurfelMap(surfel::SurfelMapConfig{});
  empty.surfels.finalize();
  empty.scans.resize(2);  // scans whose points were all filtered away
  expect_rejected_without_pose(georef::refine_local_map(empty, f.inputs, {}), "empty");
}

TEST(Refine, LeverArmIsRemovedFromGnss) {
  // A body pose in UTM 32N, its antenna 0.3 m ahead and 0.2 m above, rolled.
  const geo::GeoConverter conv("EPSG:25832", {});
  const Vector3d origin(365000.0, 5620000.0, 0.0);
  const Vector3d p_body_map(123.4, 567.8, 90.0);
  const Vector3d lever(0.3, 0.0, 0.2);
  sensors::AttitudeSample att;
  att.t = 1.0;
  att.q_enu_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Vector3d::UnitX()));
  const geo::Geodetic g0 = conv.to_geodetic(origin + p_body_map);
  const Eigen::Matrix3d R_map_body =
      georef::rot_z(conv.meridian_convergence(g0.lat_deg, g0.lon_deg)) * att.q_enu_body.toRotationMatrix();
  const geo::Geodetic g = conv.to_geodetic(origin + p_body_map + R_map_body * lever);
  sensors::GnssFix fix;
  fix.t = 1.0;
  fix.lat_deg = g.lat_deg;
  fix.lon_deg = g.lon_deg;
  fix.alt_m = g.h_m;
  sensors::GnssFix none = fix;
  none.t = 2.0;
  none.status = sensors::GnssStatus::kNoFix;
  const auto fixes = georef::gnss_to_map_fixes({fix, none}, conv, origin, lever, {att}, 1.0);
  ASSERT_EQ(fixes.size(), 1u);  // the no-fix row is skipped
  EXPECT_LT((fixes[0].p - p_body_map).norm(), 2e-3);
  // Without the lever arm the antenna position is off by |lever|.
  const auto raw = georef::gnss_to_map_fixes({fix}, conv, origin, Vector3d::Zero(), {att}, 1.0);
  EXPECT_NEAR((raw[0].p - p_body_map).norm(), lever.norm(), 2e-3);
}

}  // namespace

TEST(Refine, BackwardTrackAcceptsEarlierMapsThatALaterAcceptedOneAgreesWith) {
  georef::RefineConfig cfg;
  auto refinement = [&](double t, double kappa, double s_W, const Vector3d& shift) {
    georef::LocalMapRefinement r;
    r.searched = true;
    r.row.t = t;
    r.row.kappa_local = r.row.kappa_model = kappa;
    r.row.score = s_W;
    r.T_map_odom.translation() = shift;
    return r;
  };
  const Vector3d c(10.0, 0.0, 0.0);
  georef::BackwardTrack track(cfg);
  track.rejected(0, refinement(1.0, 150.0, 0.9, Vector3d(0.1, 0.0, 0.0)), c);   // agrees: accepted later
  track.rejected(1, refinement(2.0, 150.0, 0.9, Vector3d(2.0, 0.0, 0.0)), c);   // 2 m off the later one
  track.rejected(2, refinement(3.0, 900.0, 0.9, Vector3d::Zero()), c);          // kappa >= tracked_tau
  track.rejected(3, refinement(4.0, 150.0, 0.6, Vector3d::Zero()), c);          // s_W <= tracked_gamma
  georef::LocalMapRefinement not_searched = refinement(5.0, 150.0, 0.9, Vector3d::Zero());
  not_searched.searched = false;
  track.rejected(4, not_searched, c);
  georef::LocalMapRefinement acc = refinement(6.0, 50.0, 0.95, Vector3d::Zero());
  acc.row.accepted = true;
  EXPECT_EQ(track.accepted(acc), std::vector<std::size_t>{0});
  EXPECT_TRUE(track.accepted(acc).empty());  // forgotten once handed on
  // Too old, or switched off.
  track.rejected(5, refinement(6.5, 150.0, 0.9, Vector3d::Zero()), c);
  acc.row.t = 6.5 + cfg.tracked_max_age_s + 1.0;
  EXPECT_TRUE(track.accepted(acc).empty());
  georef::RefineConfig off = cfg;
  off.track_backward = false;
  georef::BackwardTrack none(off);
  none.rejected(0, refinement(1.0, 150.0, 0.9, Vector3d::Zero()), c);
  acc.row.t = 2.0;
  EXPECT_TRUE(none.accepted(acc).empty());
}
