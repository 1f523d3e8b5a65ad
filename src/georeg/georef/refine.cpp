#include "georeg/georef/refine.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "georeg/common/log.h"
#include "georeg/georef/slippage.h"
#include "georeg/io/csv.h"

namespace georeg::georef {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// RefineConfig::tracked_gamma / tracked_tau: what a best pose that agrees with a track must still meet.
bool within_track_thresholds(double kappa_local, double kappa_model, double s_W, const RefineConfig& cfg) {
  return kappa_local < cfg.tracked_tau && kappa_model < cfg.tracked_tau && s_W > cfg.tracked_gamma;
}

io::RefinedGnssRow rejected_row(double t, std::string reason) {
  io::RefinedGnssRow r;  // NaN pose, scores and kappas: nothing was computed
  r.t = t;
  r.accepted = false;
  r.reason = std::move(reason);
  return r;
}

bool has_surfels(const surfel::SurfelMap& m) {
  for (std::size_t l = 0; l < m.num_levels(); ++l)
    if (!m.surfels(l).empty()) return true;
  return false;
}

}  // namespace

std::vector<MapFix> gnss_to_map_fixes(const std::vector<sensors::GnssFix>& fixes, const geo::GeoConverter& conv,
                                      const Eigen::Vector3d& origin, const Eigen::Vector3d& lever,
                                      const std::vector<sensors::AttitudeSample>& attitude, double max_gap_s) {
  std::vector<MapFix> out;
  out.reserve(fixes.size());
  for (const sensors::GnssFix& f : fixes) {
    if (f.status == sensors::GnssStatus::kNoFix) continue;
    MapFix m;
    m.t = f.t;
    m.p = conv.to_world(f.lat_deg, f.lon_deg, f.alt_m) - origin;
    const Eigen::Matrix3d R_map_enu = rot_z(conv.meridian_convergence(f.lat_deg, f.lon_deg));
    if (lever.squaredNorm() > 0.0) {
      const auto q = interpolate_attitude(attitude, f.t, max_gap_s);
      // Without attitude the body is taken as level (the lever arm is mostly vertical on UAVs).
      const Eigen::Matrix3d R_map_body = q ? Eigen::Matrix3d(R_map_enu * q->toRotationMatrix()) : R_map_enu;
      m.p -= R_map_body * lever;
    }
    m.var = (R_map_enu * f.cov_m2.asDiagonal() * R_map_enu.transpose()).diagonal();
    if (!m.p.allFinite()) continue;  // PROJ could not convert this fix
    out.push_back(m);
  }
  return out;
}

LocalMapRefinement refine_local_map(const odometry::LocalMap& W, const RefineInputs& in, const RefineConfig& cfg,
                                    bool debug) {
  LocalMapRefinement out;
  const double t_ref = W.t_ref;
  if (!in.model_surfels || !in.height_map || in.height_map->empty()) {
    out.row = rejected_row(t_ref, "no model (surfel map / height map missing)");
    return out;
  }
  // Empty after the semantic filter: nothing to register.
  if (!has_surfels(W.surfels) || W.num_points() == 0) {
    out.row = rejected_row(t_ref, "empty filtered local map (no ground or building points)");
    return out;
  }
  // [P] III-C: horizontal position from GNSS at the reference time.
  std::string why;
  const auto p_gnss = interpolate_fix(in.fixes, t_ref, cfg.initial_pose, &why);
  const bool track_fresh = cfg.track_position && in.tracked_map_odom && t_ref >= in.tracked_map_odom->first &&
                           t_ref - in.tracked_map_odom->first <= cfg.tracked_max_age_s;
  if (!p_gnss && !track_fresh) {
    out.row = rejected_row(t_ref, "no GNSS within the local map's window: " + why);
    return out;
  }
  // A GNSS drop-out longer than the interpolation allows: with a tracked pose
  // (the last accepted local map carried on by the odometry) the search is
  // centred on that instead (beyond [P]).
  const bool init_from_track = !p_gnss;
  // [P] III-C: orientation from the IMU / magnetometer attitude.
  const auto q_enu_body = interpolate_attitude(in.attitude, t_ref, cfg.max_attitude_gap_s);
  if (!q_enu_body) {
    out.row = rejected_row(t_ref, "no attitude within " + std::to_string(cfg.max_attitude_gap_s) + " s of t_ref");
    return out;
  }
  const Eigen::Matrix3d R_map_body = rot_z(in.meridian_convergence_rad) * q_enu_body->toRotationMatrix();
  // The odom frame is gravity-aligned: keep only the yaw of R_map_odom.
  const bool search_yaw = cfg.grid.yaw_search == YawSearch::kOn ||
                          (cfg.grid.yaw_search == YawSearch::kAuto && !in.has_magnetometer);
  GridSearchConfig grid = cfg.grid;
  double yaw_map_odom = yaw_of(R_map_body * W.T_odom_body_ref.linear().transpose());
  if (search_yaw && cfg.track_yaw && in.tracked_yaw_map_odom) {
    yaw_map_odom = *in.tracked_yaw_map_odom;
    grid.yaw_range_deg = cfg.tracked_yaw_range_deg;
    grid.yaw_step_deg = cfg.tracked_yaw_step_deg;
    out.yaw_tracked = true;
  }
  const Eigen::Matrix3d R_map_odom = rot_z(yaw_map_odom);
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  T_map_odom.linear() = R_map_odom;
  if (init_from_track) {
    T_map_odom = in.tracked_map_odom->second;  // its yaw and height too
    spdlog::debug("local map {}: no GNSS within the window ({}): searching around the tracked pose", W.id, why);
  } else {
    T_map_odom.translation() = *p_gnss - R_map_odom * W.T_odom_body_ref.translation();
  }

  // [P] III-C: "initialize the height from the model's height map".
  if (cfg.initial_pose.height_source == HeightSource::kModel && !init_from_track) {
    std::vector<Eigen::Vector3d> ground;
    ground.reserve(W.ground_points_odom.size());
    for (const auto& p : W.ground_points_odom) ground.push_back(T_map_odom * p.cast<double>());
    if (const auto dz = ground_height_offset(*in.height_map, ground, cfg.initial_pose.min_ground_points)) {
      T_map_odom.translation().z() += *dz;
      out.height_from_model = true;
    }
  }
  out.T_map_body_init = T_map_odom * W.T_odom_body_ref;

  // Scans for s_W, voxel filtered once ([P] III-D), and the extent check.
  LocalMapInput local;
  local.surfels = &W.surfels;
  local.height_blocks = in.height_blocks;
  local.T_map_local_init = T_map_odom;
  local.center_local = W.center_odom;
  local.search_yaw = search_yaw && grid.yaw_range_deg > 0.0;
  if (out.height_from_model) {
    local.ground_points_local = &W.ground_points_odom;
    local.min_ground_points = cfg.initial_pose.min_ground_points;
  }
  if (track_fresh) {
    if (!init_from_track) local.extra_initial_poses.push_back(in.tracked_map_odom->second);
    out.position_tracked = true;
    out.initial_from_track = init_from_track;
  }
  std::size_t n_points = 0;
  for (const auto& s : W.scans) {
    ScanRays rays;
    rays.origin = s.origin_odom;
    rays.points = scoring_points(s.points_odom, cfg.plausibility);
    n_points += rays.points.size();
    local.scans.push_back(std::move(rays));
  }
  if (n_points == 0) {
    out.row = rejected_row(t_ref, "empty filtered local map (no scan points)");
    return out;
  }
  auto fraction_on_model = [&](const Eigen::Isometry3d& T) {
    std::size_t on = 0;
    for (const auto& rays : local.scans)
      for (const auto& p : rays.points) {
        const Eigen::Vector3d q = T * p.cast<double>();
        on += std::isnan(in.height_map->height_at(q.x(), q.y())) ? 0 : 1;
      }
    return double(on) / double(n_points);
  };
  double inside = fraction_on_model(T_map_odom);
  if (inside < cfg.min_points_in_model && out.position_tracked && !out.initial_from_track) {
    // GNSS far off (a gross outlier): search around the tracked pose instead.
    const Eigen::Isometry3d& T_track = in.tracked_map_odom->second;
    const double inside_track = fraction_on_model(T_track);
    if (inside_track >= cfg.min_points_in_model) {
      spdlog::debug("local map {}: {:.0f} % on the model at the GNSS pose, {:.0f} % at the tracked pose: "
                    "searching around the tracked pose", W.id, 100.0 * inside, 100.0 * inside_track);
      inside = inside_track;
      local.T_map_local_init = T_track;
      local.extra_initial_poses.clear();   // the grid is centred on it now
      local.ground_points_local = nullptr;  // keep the tracked height
      out.T_map_body_init = T_track * W.T_odom_body_ref;
      out.initial_from_track = true;
    }
  }
  if (inside < cfg.min_points_in_model) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "local map outside the model's extent (%.0f %% of its points on the model, need %.0f %%)",
                  100.0 * inside, 100.0 * cfg.min_points_in_model);
    out.row = rejected_row(t_ref, buf);
    return out;
  }

  RefinementResult r =
      refine_local_map(*in.model_surfels, *in.height_map, local, grid, cfg.plausibility, cfg.acceptance);
  if (!r.accepted && out.position_tracked && !r.hypotheses.empty() &&
      within_track_thresholds(r.kappa_local, r.kappa_model, r.score, cfg)) {
    if (poses_agree(r.T_ref, in.tracked_map_odom->second, W.center_odom, cfg.tracked_agreement_m)) {
      r.accepted = true;
      r.reason.clear();
      out.accepted_by_track = true;
    }
  }
  out.searched = true;
  out.n_unique = r.n_unique;
  out.T_map_odom = r.T_ref;
  io::RefinedGnssRow& row = out.row;
  row.t = t_ref;
  row.accepted = r.accepted;
  row.reason = r.reason;
  row.n_hypotheses = static_cast<long long>(r.n_hypotheses);
  row.search_ms = r.search_ms;
  if (!r.hypotheses.empty()) {  // a converged pose exists (also for rejected rows: for plotting)
    const Eigen::Isometry3d T_map_body = r.T_ref * W.T_odom_body_ref;
    row.p_world = T_map_body.translation() + in.origin;
    row.q_world_body = Eigen::Quaterniond(T_map_body.linear()).normalized();
    row.score = r.score;
    row.kappa_local = r.kappa_local;
    row.kappa_model = r.kappa_model;
  }
  if (debug) {
    for (std::size_t i = 0; i < r.hypotheses.size(); ++i) {
      const Hypothesis& h = r.hypotheses[i];
      HypothesisRecord rec;
      rec.local_map = W.id;
      rec.t_ref = t_ref;
      rec.offset = h.offset;
      rec.p_world_init = (h.T_init * W.T_odom_body_ref).translation() + in.origin;
      const Eigen::Isometry3d T = h.registration.T_model_scene * W.T_odom_body_ref;
      rec.p_world = T.translation() + in.origin;
      rec.yaw_rad = yaw_of(T.linear());
      rec.s_W = h.plausibility.s_W;
      rec.s_W_points = h.plausibility.points;
      if (i == 0) {
        rec.kappa_local = r.kappa_local;
        rec.kappa_model = r.kappa_model;
      } else {
        const SlippageResult s = slippage(*in.model_surfels, W.surfels, h.registration.T_model_scene,
                                          cfg.grid.registration.association, cfg.acceptance.slippage);
        rec.kappa_local = s.kappa_local;
        rec.kappa_model = s.kappa_model;
      }
      rec.merged = h.merged;
      rec.best = i == 0;
      rec.accepted = i == 0 && r.accepted;
      out.hypotheses.push_back(rec);
    }
  }
  return out;
}

bool poses_agree(const Eigen::Isometry3d& T_a, const Eigen::Isometry3d& T_b, const Eigen::Vector3d& center_odom,
                 double max_m) {
  return (T_a * center_odom - T_b * center_odom).norm() <= max_m;
}

bool acceptable_with_track(const LocalMapRefinement& r, const RefineConfig& cfg) {
  return r.searched && !r.row.accepted && within_track_thresholds(r.row.kappa_local, r.row.kappa_model, r.row.score, cfg);
}

void BackwardTrack::rejected(std::size_t row, const LocalMapRefinement& r, const Eigen::Vector3d& center_odom) {
  if (!config_.track_backward || !config_.track_position || !acceptable_with_track(r, config_)) return;
  kept_.push_back({row, r.row.t, r.T_map_odom, center_odom});
}

std::vector<std::size_t> BackwardTrack::accepted(const LocalMapRefinement& r) {
  std::vector<std::size_t> rows;
  for (const Kept& k : kept_) {
    if (!(r.row.t >= k.t && r.row.t - k.t <= config_.tracked_max_age_s)) continue;
    if (poses_agree(k.T_map_odom, r.T_map_odom, k.center_odom, config_.tracked_agreement_m)) rows.push_back(k.row);
  }
  kept_.clear();
  return rows;
}

void write_hypotheses_csv(const std::string& path, const std::vector<HypothesisRecord>& records) {
  io::CsvWriter w(path, {"local_map", "t_ref", "dx", "dy", "dyaw_deg", "x_init", "y_init", "x", "y", "z", "yaw_deg",
                         "s_W", "s_W_points", "kappa_local", "kappa_model", "merged", "best", "accepted"});
  for (const HypothesisRecord& r : records) {
    w.add_int(static_cast<long long>(r.local_map)).add_time(r.t_ref);
    w.add(r.offset.x()).add(r.offset.y()).add(r.offset.z() * kRadToDeg);
    w.add(r.p_world_init.x()).add(r.p_world_init.y());
    w.add(r.p_world.x()).add(r.p_world.y()).add(r.p_world.z()).add(r.yaw_rad * kRadToDeg);
    w.add(r.s_W).add_int(static_cast<long long>(r.s_W_points)).add(r.kappa_local).add(r.kappa_model);
    w.add_int(r.merged).add_int(r.best ? 1 : 0).add_int(r.accepted ? 1 : 0);
    w.end_row();
  }
  w.close();
}

}  // namespace georeg::georef
