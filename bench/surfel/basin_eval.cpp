// Registration basin of a local map against the model surfel map, on a
// simulated flight (issue 5, "Measured on simulated flights"): how often the
// registration the grid search runs ([P] III-C; georef/grid_search.cpp, one
// hypothesis) comes back to the right pose from a random initial error, and
// how long one such registration takes (the unit the grid search repeats).
//
//   georeg_basin_eval --data DATASET --model MODEL_DIR --odometry-tum OUT/odometry.tum
//                     [--trials 200] [--seed 1] [--max-translation-m 1.5] [--max-rotation-deg 5]
//                     [--mode 3d|yaw] [--shell] [--threads 1,2] [--check-grid-search 10]
//                     [--csv FILE] [--set key=value ...]   (keys of `georeg refine --config`)
//
// Local maps: rebuilt from the dataset with the odometry poses of
// --odometry-tum (odometry::run_odometry, external odometry: exactly the local
// maps `georeg refine` builds when it reuses OUT/odometry.tum), surfel levels
// = the model's.
// Truth of a local map: T_map_odom,true = T_map_body,true(t_ref) · T_odom_body,ref⁻¹
// (truth/trajectory.tum minus the model origin).
// Trial k: local map k mod M; initial error Δ applied about the local map's
// centre c (map frame): T_init = Δ · T_map_odom,true with
//   mode 3d : translation |t| ~ U[0, max_t] in a direction uniform on the sphere,
//             rotation angle ~ U[0, max_r] about an axis uniform on the sphere
//   mode yaw: horizontal translation (direction uniform on the circle), rotation about z
//   --shell : |t| = max_t and angle = max_r exactly (the worst case of the range)
// (std::mt19937_64 seeded with --seed, 53-bit uniforms: deterministic.)
// Registration: georef's grid search for one hypothesis (coarse levels with
// grid.coarse_lm and grid.coarse_neighbourhood, finest with registration.lm and
// fine_plane_ratio; a level with too few associations keeps the previous pose);
// --check-grid-search N compares the first N trials with
// georef::refine_local_map(R = 0) and fails on any difference.
// Errors: at the body position at t_ref (what refined_gnss.csv reports) and the
// rotation angle, against
//   (a) T_a = the same registration started at the true pose (the basin proper), and
//   (b) the truth (the simulated world has facade offsets vs the model, so the
//       model optimum is not the truth).
// Converged when both errors are within --tol-translation-m (0.05) / --tol-rotation-deg (0.2).
// Experiments (not what the grid search does): --recentre (each local map in a
// frame centred on itself), --fine-points VOXEL_M (finest level point-to-surfel
// with the local map's points on a VOXEL_M grid instead of its surfels).
// Results and their reading: docs/results.md "Registration basin ... NRW tile".
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/georef/grid_search.h"
#include "georeg/georef/plausibility.h"
#include "georeg/georef/refine_run.h"
#include "georeg/georef/slippage.h"
#include "georeg/io/config.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_cache.h"
#include "georeg/odometry/external_odometry.h"
#include "georeg/odometry/run_odometry.h"
#include "georeg/surfel/registration.h"

namespace {

constexpr double kBasinDegToRad = M_PI / 180.0;

struct BasinOptions {
  std::string data, model_dir, odometry_tum, csv;
  std::vector<std::string> overrides;
  int trials = 200;
  std::uint64_t seed = 1;
  double max_translation_m = 1.5, max_rotation_deg = 5.0;
  double tol_translation_m = 0.05, tol_rotation_deg = 0.2;
  bool yaw_mode = false, shell = false;
  bool recentre = false;  // rebuild each local map in a frame centred on it (experiment)
  double fine_points_voxel_m = 0.0;  // > 0: finest level point-to-surfel with points on this voxel grid (experiment)
  std::vector<int> threads{1, 2};
  int check_grid_search = 10;
};

struct BasinLocalMap {
  georeg::odometry::LocalMap map;
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();  // map <- odom
  Eigen::Isometry3d T_a = Eigen::Isometry3d::Identity();     // registration from T_true
  Eigen::Vector3d p_body = Eigen::Vector3d::Zero();          // body at t_ref, odom frame
  double a_err_t = 0.0, a_err_r = 0.0;                       // T_a vs truth
  double kappa_local = 0.0, kappa_model = 0.0, s_W = 0.0;    // at T_a
  int a_iterations = 0;
  std::size_t surfels_finest = 0, walls_finest = 0;  // walls: |n_z| < 0.5
  std::vector<Eigen::Vector3f> fine_points;          // --fine-points: voxel-filtered points (odom)
  std::vector<Eigen::Isometry3d> T_a_levels;                 // T_a after each level
  Eigen::Vector3d a_dt = Eigen::Vector3d::Zero(), a_dr_deg = Eigen::Vector3d::Zero();  // T_a - truth, map axes
};

struct BasinTrial {
  std::size_t map = 0;
  double init_t = 0.0, init_r_deg = 0.0;
  double err_a_t = 0.0, err_a_r = 0.0, err_b_t = 0.0, err_b_r = 0.0;
  bool ok_a = false, ok_b = false, converged_flag = false;
  int iterations = 0;
  std::vector<double> ms;  // per thread setting
  std::vector<double> level_err_t;  // after each level, vs T_a after the same level [m]
};

double basin_uniform(std::mt19937_64& rng) { return double(rng() >> 11) * (1.0 / 9007199254740992.0); }

Eigen::Vector3d basin_unit_vector(std::mt19937_64& rng, bool horizontal) {
  if (horizontal) {
    const double a = 2.0 * M_PI * basin_uniform(rng);
    return {std::cos(a), std::sin(a), 0.0};
  }
  const double z = 2.0 * basin_uniform(rng) - 1.0, a = 2.0 * M_PI * basin_uniform(rng);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(a), r * std::sin(a), z};
}

double basin_percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - double(i)) * (v[j] - v[i]);
}

// Translation error at the body position p (odom frame) and rotation angle [deg].
void basin_pose_error(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B, const Eigen::Vector3d& p, double& et,
                      double& er_deg) {
  et = (A * p - B * p).norm();
  er_deg = Eigen::AngleAxisd(A.linear().transpose() * B.linear()).angle() / kBasinDegToRad;
}

// georef::refine_local_map's registration of ONE hypothesis (grid_search.cpp):
// level by level, coarse levels with the coarse LM / neighbourhood, the finest
// with registration.lm and fine_plane_ratio (grid_search_level_config), no
// information matrix (only the kept hypothesis gets one); a skipped level, or one
// grid_search_level_kept drops, keeps the pose.
georeg::surfel::RegistrationResult basin_grid_search_registration(const georeg::surfel::SurfelMap& model,
                                                                  const georeg::surfel::SurfelMap& local,
                                                                  const Eigen::Isometry3d& T_init,
                                                                  const georeg::georef::GridSearchConfig& grid,
                                                                  const std::vector<double>& cells,
                                                                  std::vector<Eigen::Isometry3d>* level_poses = nullptr,
                                                                  const std::vector<Eigen::Vector3f>* fine_points = nullptr) {
  georeg::surfel::RegistrationResult acc;
  if (level_poses) level_poses->clear();
  acc.T_model_scene = T_init;
  for (std::size_t li = 0; li < cells.size(); ++li) {
    const georeg::surfel::RegistrationConfig cfg = georeg::georef::grid_search_level_config(grid, cells, li);
    // --fine-points (experiment, not the grid search): the finest level registers
    // the local map's points instead of its surfels (no scene grid).
    georeg::surfel::RegistrationResult r =
        fine_points && li + 1 == cells.size()
            ? georeg::surfel::register_points_to_surfels(model, *fine_points, acc.T_model_scene, cfg)
            : georeg::surfel::register_surfels(model, local, acc.T_model_scene, cfg,
                                               georeg::surfel::Information::kSkip);  // as the grid search
    if (georeg::georef::grid_search_level_kept(grid, cells, li, acc.T_model_scene, r)) {
      r.iterations += acc.iterations;
      acc = std::move(r);
    }
    if (level_poses) level_poses->push_back(acc.T_model_scene);
  }
  return acc;
}

bool basin_has_cell(const georeg::surfel::SurfelMap& m, double c) {
  for (std::size_t l = 0; l < m.num_levels(); ++l)
    if (std::abs(m.cell_size(l) - c) <= 1e-9 * c) return true;
  return false;
}

std::vector<double> basin_shared_cells(const georeg::surfel::SurfelMap& model, const georeg::surfel::SurfelMap& local,
                                       const georeg::surfel::RegistrationConfig& cfg) {
  std::vector<double> cells = cfg.cell_sizes_m;
  if (cells.empty())
    for (std::size_t l = 0; l < model.num_levels(); ++l) cells.push_back(model.cell_size(l));
  std::vector<double> out;
  for (double c : cells)
    if (basin_has_cell(model, c) && basin_has_cell(local, c)) out.push_back(c);
  return out;
}

// --recentre: the local map's points, surfels and poses in a frame shifted by c
// (its centre rounded to a multiple of the coarsest model cell, so the cells
// and surfels are the same as in the odom frame): odom' = odom - c. The
// right-perturbation tangent of the registration then rotates about a point
// near the map instead of the odom origin (up to ~200 m away on a flight).
void basin_recentre(georeg::odometry::LocalMap& m, const georeg::surfel::SurfelMap& model) {
  double coarsest = 0.0;
  for (std::size_t l = 0; l < model.num_levels(); ++l) coarsest = std::max(coarsest, model.cell_size(l));
  const Eigen::Vector3d c = (m.center_odom / coarsest).array().round().matrix() * coarsest;
  const Eigen::Vector3f cf = c.cast<float>();
  georeg::surfel::SurfelMap sm(m.surfels.config());
  for (auto& s : m.scans) {
    for (auto& p : s.points_odom) p -= cf;
    s.origin_odom -= c;
    s.T_odom_body.translation() -= c;
    sm.add(s.points_odom, Eigen::Isometry3d::Identity());
  }
  sm.finalize();
  m.surfels = std::move(sm);
  m.center_odom -= c;
  m.T_odom_body_ref.translation() -= c;
}

std::vector<int> basin_parse_ints(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stoi(item));
  return out;
}

int basin_parse(int argc, char** argv, BasinOptions& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--shell") {
      o.shell = true;
      continue;
    }
    if (k == "--recentre") {
      o.recentre = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n", k.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (k == "--data") o.data = v;
    else if (k == "--model") o.model_dir = v;
    else if (k == "--odometry-tum") o.odometry_tum = v;
    else if (k == "--csv") o.csv = v;
    else if (k == "--set") o.overrides.push_back(v);
    else if (k == "--trials") o.trials = std::stoi(v);
    else if (k == "--seed") o.seed = std::stoull(v);
    else if (k == "--max-translation-m") o.max_translation_m = std::stod(v);
    else if (k == "--max-rotation-deg") o.max_rotation_deg = std::stod(v);
    else if (k == "--tol-translation-m") o.tol_translation_m = std::stod(v);
    else if (k == "--tol-rotation-deg") o.tol_rotation_deg = std::stod(v);
    else if (k == "--threads") o.threads = basin_parse_ints(v);
    else if (k == "--check-grid-search") o.check_grid_search = std::stoi(v);
    else if (k == "--fine-points") o.fine_points_voxel_m = std::stod(v);
    else if (k == "--mode") {
      if (v != "3d" && v != "yaw") {
        std::fprintf(stderr, "--mode: expected 3d or yaw, got %s\n", v.c_str());
        return 2;
      }
      o.yaw_mode = v == "yaw";
    } else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (o.data.empty() || o.model_dir.empty() || o.odometry_tum.empty() || o.trials < 1 || o.threads.empty()) {
    std::fprintf(stderr,
                 "usage: georeg_basin_eval --data DATASET --model MODEL_DIR --odometry-tum odometry.tum "
                 "[--trials N] [--seed S] [--mode 3d|yaw] [--shell] [--threads 1,2] [--set key=value]\n");
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace gr = georeg;
  BasinOptions o;
  if (const int rc = basin_parse(argc, argv, o)) return rc;
  try {
    const gr::io::Dataset ds = gr::io::open_dataset(o.data);
    if (!ds.truth_trajectory) throw gr::InputError(o.data, "", "expected truth/trajectory.tum (a simulated dataset)");
    gr::georef::RefineRunConfig cfg;
    gr::io::apply_config_overrides(cfg, o.overrides);
    const gr::model::BuiltModel model = gr::model::load_model_cache(gr::model::model_cache_path(o.model_dir));
    cfg.odometry.local_maps.surfels.cell_sizes_m = model.surfels.config().cell_sizes_m;  // as run_refine
    const gr::georef::GridSearchConfig& grid = cfg.refine.grid;

    // Local maps exactly as `georeg refine` rebuilds them from OUT/odometry.tum.
    gr::odometry::RunOptions ropt;
    ropt.external_tum = o.odometry_tum;
    ropt.quiet = true;
    std::vector<BasinLocalMap> maps;
    gr::odometry::RunCallbacks cb;
    cb.on_local_map = [&](gr::odometry::LocalMap&& m) {
      BasinLocalMap b;
      b.map = std::move(m);
      maps.push_back(std::move(b));
    };
    const gr::Stopwatch w_odo;
    gr::odometry::run_odometry(ds, cfg.odometry, ropt, cb);
    std::fprintf(stderr, "%zu local maps rebuilt from %s in %.1f s\n", maps.size(), o.odometry_tum.c_str(),
                 w_odo.seconds());

    // Truth and the registration from the truth (reference (a)) per local map.
    std::vector<BasinLocalMap> usable;
    for (auto& b : maps) {
      const auto Tb = gr::odometry::interpolate_pose(*ds.truth_trajectory, b.map.t_ref, 0.1);
      const auto cells = basin_shared_cells(model.surfels, b.map.surfels, grid.registration);
      if (!Tb || cells.empty()) {
        std::fprintf(stderr, "local map %zu (t_ref %.2f): %s, skipped\n", b.map.id, b.map.t_ref,
                     !Tb ? "no truth pose" : "no shared surfel level");
        continue;
      }
      if (o.recentre) basin_recentre(b.map, model.surfels);
      Eigen::Isometry3d T_map_body = *Tb;
      T_map_body.translation() -= model.origin;
      b.T_true = T_map_body * b.map.T_odom_body_ref.inverse();  // (recentred: the shift is in T_odom_body_ref)
      b.p_body = b.map.T_odom_body_ref.translation();
      if (o.fine_points_voxel_m > 0.0) {
        std::unordered_set<std::uint64_t> seen;
        const double inv = 1.0 / o.fine_points_voxel_m;
        for (const auto& s : b.map.scans)
          for (const auto& p : s.points_odom) {
            const auto key = [&](float x) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x * inv)) & 0x1FFFFF); };
            if (seen.insert(key(p.x()) | key(p.y()) << 21 | key(p.z()) << 42).second) b.fine_points.push_back(p);
          }
      }
      const auto* fp = o.fine_points_voxel_m > 0.0 ? &b.fine_points : nullptr;
      const auto ra = basin_grid_search_registration(model.surfels, b.map.surfels, b.T_true, grid, cells, &b.T_a_levels, fp);
      b.T_a = ra.T_model_scene;
      b.a_iterations = ra.iterations;
      basin_pose_error(b.T_a, b.T_true, b.p_body, b.a_err_t, b.a_err_r);
      b.a_dt = b.T_a * b.p_body - b.T_true * b.p_body;
      const Eigen::AngleAxisd aa(b.T_a.linear() * b.T_true.linear().transpose());
      b.a_dr_deg = aa.axis() * aa.angle() / kBasinDegToRad;
      const auto slip = gr::georef::slippage(model.surfels, b.map.surfels, b.T_a, grid.registration.association,
                                             cfg.refine.acceptance.slippage);
      b.kappa_local = slip.kappa_local;
      b.kappa_model = slip.kappa_model;
      std::vector<gr::georef::ScanRays> rays;
      for (const auto& s : b.map.scans) {
        gr::georef::ScanRays r;
        r.origin = s.origin_odom;
        r.points = gr::georef::scoring_points(s.points_odom, cfg.refine.plausibility);
        rays.push_back(std::move(r));
      }
      b.s_W = gr::georef::plausibility_score(model.height_map, rays, b.T_a, cfg.refine.plausibility).s_W;
      const std::size_t fl = b.map.surfels.num_levels() - 1;
      b.surfels_finest = b.map.surfels.surfels(fl).size();
      for (const auto& sf : b.map.surfels.surfels(fl)) b.walls_finest += std::abs(sf.normal.z()) < 0.5 ? 1 : 0;
      b.map.scans.clear();  // only the surfels are registered
      b.map.ground_points_odom.clear();
      usable.push_back(std::move(b));
    }
    if (o.fine_points_voxel_m > 0.0) {
      std::size_t n = 0;
      for (const auto& b : usable) n += b.fine_points.size();
      std::fprintf(stderr, "--fine-points %.2f m: %.0f points per local map on average\n", o.fine_points_voxel_m,
                   usable.empty() ? 0.0 : double(n) / double(usable.size()));
    }
    if (usable.empty()) throw gr::InputError(o.data, "", "no local map with a truth pose and a shared surfel level");
    const auto cells_of = [&](const BasinLocalMap& b) {
      return basin_shared_cells(model.surfels, b.map.surfels, grid.registration);
    };

    // Trials: initial errors, deterministic.
    std::mt19937_64 rng(o.seed);
    std::vector<BasinTrial> trials(static_cast<std::size_t>(o.trials));
    std::vector<Eigen::Isometry3d> T_inits(trials.size());
    for (std::size_t k = 0; k < trials.size(); ++k) {
      BasinTrial& t = trials[k];
      t.map = k % usable.size();
      const BasinLocalMap& b = usable[t.map];
      const Eigen::Vector3d dir = basin_unit_vector(rng, o.yaw_mode);
      const Eigen::Vector3d axis = o.yaw_mode ? Eigen::Vector3d::UnitZ() : basin_unit_vector(rng, false);
      t.init_t = o.max_translation_m * (o.shell ? 1.0 : basin_uniform(rng));
      t.init_r_deg = o.max_rotation_deg * (o.shell ? 1.0 : basin_uniform(rng));
      const Eigen::Matrix3d R = Eigen::AngleAxisd(t.init_r_deg * kBasinDegToRad, axis).toRotationMatrix();
      const Eigen::Vector3d c = b.T_true * b.map.center_odom;  // rotate about the local map centre
      Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
      D.linear() = R;
      D.translation() = c - R * c + t.init_t * dir;
      T_inits[k] = D * b.T_true;
    }

    // Run every trial under each thread setting; the poses must not depend on it.
    std::vector<Eigen::Isometry3d> first_pose(trials.size());
    bool thread_mismatch = false;
    for (std::size_t ti = 0; ti < o.threads.size(); ++ti) {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads[ti]));
      for (std::size_t k = 0; k < trials.size(); ++k) {
        BasinTrial& t = trials[k];
        const BasinLocalMap& b = usable[t.map];
        const auto cells = cells_of(b);
        std::vector<Eigen::Isometry3d> lp;
        const gr::Stopwatch sw;
        const auto r = basin_grid_search_registration(model.surfels, b.map.surfels, T_inits[k], grid, cells, &lp,
                                                      o.fine_points_voxel_m > 0.0 ? &b.fine_points : nullptr);
        t.ms.push_back(sw.milliseconds());
        if (ti == 0) {
          for (std::size_t l = 0; l < lp.size() && l < b.T_a_levels.size(); ++l) {
            double et = 0.0, er = 0.0;
            basin_pose_error(lp[l], b.T_a_levels[l], b.p_body, et, er);
            t.level_err_t.push_back(et);
          }
          first_pose[k] = r.T_model_scene;
          t.iterations = r.iterations;
          t.converged_flag = r.converged;
          basin_pose_error(r.T_model_scene, b.T_a, b.p_body, t.err_a_t, t.err_a_r);
          basin_pose_error(r.T_model_scene, b.T_true, b.p_body, t.err_b_t, t.err_b_r);
          t.ok_a = t.err_a_t <= o.tol_translation_m && t.err_a_r <= o.tol_rotation_deg;
          t.ok_b = t.err_b_t <= o.tol_translation_m && t.err_b_r <= o.tol_rotation_deg;
        } else if (!r.T_model_scene.isApprox(first_pose[k], 1e-12)) {
          thread_mismatch = true;
        }
      }
    }

    // The replica equals the grid search's own registration (R = 0: one hypothesis).
    int check_fail = 0;
    const int n_check = o.fine_points_voxel_m > 0.0 ? 0 : std::min<int>(o.check_grid_search, o.trials);
    for (int k = 0; k < n_check; ++k) {
      const BasinLocalMap& b = usable[trials[std::size_t(k)].map];
      gr::georef::GridSearchConfig g = grid;
      g.radius_m = 0.0;
      g.yaw_search = gr::georef::YawSearch::kOff;
      gr::georef::LocalMapInput in;
      in.surfels = &b.map.surfels;
      in.T_map_local_init = T_inits[std::size_t(k)];
      in.center_local = b.map.center_odom;
      const auto rr = gr::georef::refine_local_map(model.surfels, model.height_map, in, g,
                                                   cfg.refine.plausibility, cfg.refine.acceptance);
      if (rr.hypotheses.empty() || !rr.hypotheses.front().registration.T_model_scene.isApprox(first_pose[std::size_t(k)], 1e-12)) {
        ++check_fail;
        std::fprintf(stderr, "check: trial %d differs from georef::refine_local_map(R = 0)\n", k);
      }
    }

    // Per local map.
    std::printf("# basin: %s, %zu local maps, %d trials, mode %s%s, max %.2f m / %.1f deg, tolerance %.3f m / %.2f deg, seed %llu\n",
                o.data.c_str(), usable.size(), o.trials, o.yaw_mode ? "yaw (horizontal + yaw)" : "3d (ball + any axis)",
                o.shell ? " (shell: exactly the maximum)" : "", o.max_translation_m, o.max_rotation_deg,
                o.tol_translation_m, o.tol_rotation_deg, static_cast<unsigned long long>(o.seed));
    std::printf("\n| map | t_ref [s] | finest surfels (walls, abs(n_z) < 0.5) | T_a vs truth [m / deg] | T_a - truth: dx dy dz [m], rx ry rz [deg] (map axes) | kappa local / model | s_W | trials | ok (a) | ok (b) |\n"
                "|---|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t m = 0; m < usable.size(); ++m) {
      const BasinLocalMap& b = usable[m];
      int n = 0, a = 0, bb = 0;
      for (const auto& t : trials)
        if (t.map == m) {
          ++n;
          a += t.ok_a;
          bb += t.ok_b;
        }
      std::printf("| %zu | %.1f | %zu (%zu) | %.3f / %.3f | %+.3f %+.3f %+.3f, %+.2f %+.2f %+.2f | %.1f / %.1f | %.3f | %d | %d | %d |\n",
                  b.map.id, b.map.t_ref, b.surfels_finest, b.walls_finest, b.a_err_t, b.a_err_r, b.a_dt.x(), b.a_dt.y(), b.a_dt.z(),
                  b.a_dr_deg.x(), b.a_dr_deg.y(), b.a_dr_deg.z(), b.kappa_local, b.kappa_model, b.s_W, n, a, bb);
    }

    // Summary.
    const auto summary = [&](const char* name, auto&& keep) {
      std::vector<double> eat, ear, ebt, ebr, ms1, it;
      std::vector<std::vector<double>> ms(o.threads.size());
      int n = 0, oka = 0, okb = 0;
      for (const auto& t : trials) {
        if (!keep(t)) continue;
        ++n;
        oka += t.ok_a;
        okb += t.ok_b;
        eat.push_back(t.err_a_t);
        ear.push_back(t.err_a_r);
        ebt.push_back(t.err_b_t);
        ebr.push_back(t.err_b_r);
        it.push_back(t.iterations);
        for (std::size_t ti = 0; ti < o.threads.size(); ++ti) ms[ti].push_back(t.ms[ti]);
      }
      if (n == 0) return;
      std::printf("| %s | %d | %d (%.1f %%) | %d (%.1f %%) | %.3f / %.3f / %.3f | %.3f / %.3f / %.3f | %.3f / %.3f / %.3f | %.3f / %.3f / %.3f | %.0f |",
                  name, n, oka, 100.0 * oka / n, okb, 100.0 * okb / n, basin_percentile(eat, 0.5),
                  basin_percentile(eat, 0.95), basin_percentile(eat, 1.0), basin_percentile(ear, 0.5),
                  basin_percentile(ear, 0.95), basin_percentile(ear, 1.0), basin_percentile(ebt, 0.5),
                  basin_percentile(ebt, 0.95), basin_percentile(ebt, 1.0), basin_percentile(ebr, 0.5),
                  basin_percentile(ebr, 0.95), basin_percentile(ebr, 1.0), basin_percentile(it, 0.5));
      for (std::size_t ti = 0; ti < o.threads.size(); ++ti)
        std::printf(" %.2f / %.2f |", basin_percentile(ms[ti], 0.5), basin_percentile(ms[ti], 0.95));
      std::printf("\n");
    };
    std::printf("\nerrors at the body position at t_ref; median / 95th pct / max\n\n"
                "| trials | n | within tol of (a) T_a | within tol of (b) truth | (a) m | (a) deg | (b) m | (b) deg | median iterations |");
    for (int th : o.threads) std::printf(" ms median / p95, %d thread%s |", th, th == 1 ? "" : "s");
    std::printf("\n|---|---|---|---|---|---|---|---|---|");
    for (std::size_t ti = 0; ti < o.threads.size(); ++ti) std::printf("---|");
    std::printf("\n");
    summary("all", [](const BasinTrial&) { return true; });
    const double tau = cfg.refine.acceptance.tau;
    summary("maps with kappa < tau at T_a", [&](const BasinTrial& t) {
      return usable[t.map].kappa_local < tau && usable[t.map].kappa_model < tau;
    });
    summary("init <= half the maximum", [&](const BasinTrial& t) {
      return t.init_t <= 0.5 * o.max_translation_m && t.init_r_deg <= 0.5 * o.max_rotation_deg;
    });
    // Where trials leave T_a's basin: after each level vs T_a after the same level.
    {
      const auto cells0 = cells_of(usable.front());
      std::printf("\nafter each level, vs the registration from the true pose after the same level (translation):\n");
      for (std::size_t l = 0; l < cells0.size(); ++l) {
        std::vector<double> e;
        int within = 0;
        for (const auto& t : trials)
          if (l < t.level_err_t.size()) {
            e.push_back(t.level_err_t[l]);
            within += t.level_err_t[l] <= o.tol_translation_m;
          }
        std::printf("  level %.2f m: within %.3f m in %d of %zu trials, median %.3f m, 95th %.3f m\n", cells0[l],
                    o.tol_translation_m, within, e.size(), basin_percentile(e, 0.5), basin_percentile(e, 0.95));
      }
    }
    // Registrations from the truth (reference (a) itself).
    std::vector<double> at, ar, ai;
    for (const auto& b : usable) {
      at.push_back(b.a_err_t);
      ar.push_back(b.a_err_r);
      ai.push_back(b.a_iterations);
    }
    std::printf("\nT_a (registration from the true pose) vs truth over %zu local maps: median / 95th / max %.3f / %.3f / "
                "%.3f m, %.3f / %.3f / %.3f deg, median iterations %.0f\n",
                usable.size(), basin_percentile(at, 0.5), basin_percentile(at, 0.95), basin_percentile(at, 1.0),
                basin_percentile(ar, 0.5), basin_percentile(ar, 0.95), basin_percentile(ar, 1.0),
                basin_percentile(ai, 0.5));
    int flag_conv = 0;
    for (const auto& t : trials) flag_conv += t.converged_flag;
    std::printf("registration's own converged flag: %d of %d trials\n", flag_conv, o.trials);
    std::printf("poses identical across thread settings: %s\n", thread_mismatch ? "NO" : "yes");
    std::printf("replica == georef::refine_local_map(R = 0) on the first %d trials: %s\n", n_check,
                check_fail ? "NO" : "yes");
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("model surfel map %.1f MB; peak RSS %.0f MB\n", double(model.surfels.memory_bytes()) / 1e6,
                double(ru.ru_maxrss) / 1024.0);

    if (!o.csv.empty()) {
      std::ofstream f(o.csv);
      f << "trial,map,init_t_m,init_r_deg,err_a_m,err_a_deg,err_b_m,err_b_deg,ok_a,ok_b,iterations";
      for (int th : o.threads) f << ",ms_" << th;
      f << "\n";
      for (std::size_t k = 0; k < trials.size(); ++k) {
        const auto& t = trials[k];
        f << k << ',' << usable[t.map].map.id << ',' << t.init_t << ',' << t.init_r_deg << ',' << t.err_a_t << ','
          << t.err_a_r << ',' << t.err_b_t << ',' << t.err_b_r << ',' << t.ok_a << ',' << t.ok_b << ','
          << t.iterations;
        for (double v : t.ms) f << ',' << v;
        f << "\n";
      }
    }
    return (thread_mismatch || check_fail) ? 3 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
