#include "georeg/georef/grid_search.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "georeg/common/log.h"
#include "georeg/georef/initial_pose.h"
#include "georeg/surfel/result.h"

namespace georeg::georef {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

double grid_search_rotation_angle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

constexpr double kGridSearchCellTol = 1e-9;  // relative tolerance when matching cell sizes

bool grid_search_has_cell(const surfel::SurfelMap& m, double cell) {
  for (std::size_t l = 0; l < m.num_levels(); ++l)
    if (std::abs(m.cell_size(l) - cell) <= kGridSearchCellTol * cell) return true;
  return false;
}

// Registration levels both maps have, in registration order (coarse → fine).
std::vector<double> grid_search_shared_cells(const surfel::SurfelMap& model, const surfel::SurfelMap& local,
                                             const surfel::RegistrationConfig& cfg) {
  std::vector<double> cells = cfg.cell_sizes_m;
  if (cells.empty())
    for (std::size_t l = 0; l < model.num_levels(); ++l) cells.push_back(model.cell_size(l));
  std::vector<double> out;
  for (double c : cells)
    if (grid_search_has_cell(model, c) && grid_search_has_cell(local, c)) out.push_back(c);
  return out;
}

// Hypotheses that converged to the same pose become one (deterministic: input
// order; the representative is the one of lowest final cost).
// Hypotheses not registered on any level yet are kept apart (or dropped with
// drop_unregistered).
std::vector<Hypothesis> grid_search_merge(std::vector<Hypothesis> hyps, double max_translation_m,
                                          double max_rotation_deg, bool drop_unregistered) {
  std::vector<Hypothesis> unique;
  for (auto& h : hyps) {
    if (h.registration.num_associations == 0) {
      if (!drop_unregistered) unique.push_back(std::move(h));
      continue;
    }
    bool merged = false;
    for (auto& u : unique) {
      if (u.registration.num_associations == 0) continue;
      const Eigen::Isometry3d& A = u.registration.T_model_scene;
      const Eigen::Isometry3d& B = h.registration.T_model_scene;
      if ((A.translation() - B.translation()).norm() < max_translation_m &&
          grid_search_rotation_angle(A.linear().transpose() * B.linear()) < max_rotation_deg * kDegToRad) {
        const int m = u.merged + h.merged;
        if (h.registration.final_cost < u.registration.final_cost) u = std::move(h);
        u.merged = m;
        merged = true;
        break;
      }
    }
    if (!merged) unique.push_back(std::move(h));
  }
  return unique;
}

}  // namespace

std::vector<Eigen::Vector3d> grid_offsets(const GridSearchConfig& cfg, bool search_yaw) {
  std::vector<double> yaws{0.0};
  if (search_yaw) {
    yaws.clear();
    const int n = std::max(1, static_cast<int>(std::floor(2.0 * cfg.yaw_range_deg / cfg.yaw_step_deg + 1e-9)));
    for (int k = 0; k < n; ++k) yaws.push_back((-cfg.yaw_range_deg + k * cfg.yaw_step_deg) * kDegToRad);
    // Put the zero offset first so the unshifted hypothesis wins ties.
    std::stable_sort(yaws.begin(), yaws.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  }
  const int n = static_cast<int>(std::floor(cfg.radius_m / cfg.step_m + 1e-9));
  std::vector<Eigen::Vector3d> out;
  for (double yaw : yaws) {
    out.emplace_back(0.0, 0.0, yaw);
    for (int iy = -n; iy <= n; ++iy) {
      for (int ix = -n; ix <= n; ++ix) {
        if (ix == 0 && iy == 0) continue;
        const double dx = ix * cfg.step_m, dy = iy * cfg.step_m;
        if (dx * dx + dy * dy <= cfg.radius_m * cfg.radius_m + 1e-9) out.emplace_back(dx, dy, yaw);
      }
    }
  }
  return out;
}

Eigen::Isometry3d apply_offset(const Eigen::Isometry3d& T_init, const Eigen::Vector3d& center_local,
                               const Eigen::Vector3d& offset) {
  const Eigen::Vector3d c_map = T_init * center_local;
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = rot_z(offset.z());
  D.translation() = c_map - D.linear() * c_map + Eigen::Vector3d(offset.x(), offset.y(), 0.0);
  return D * T_init;
}

Eigen::Vector3d offset_to(const Eigen::Isometry3d& T_init, const Eigen::Vector3d& center_local,
                          const Eigen::Isometry3d& T_target) {
  // D = T_target · T_init⁻¹ = rotation about z by dyaw about c_map plus (dx, dy).
  const Eigen::Isometry3d D = T_target * T_init.inverse();
  const double dyaw = std::atan2(D.linear()(1, 0), D.linear()(0, 0));
  const Eigen::Vector3d c_map = T_init * center_local;
  const Eigen::Vector3d t = D.translation() - (c_map - rot_z(dyaw) * c_map);
  return {t.x(), t.y(), dyaw};
}

bool grid_search_level_kept(const GridSearchConfig& grid, const std::vector<double>& cells, std::size_t level,
                            const Eigen::Isometry3d& T_before, const surfel::RegistrationResult& r) {
  if (r.iterations == 0) return false;
  if (level == 0 || !(grid.max_level_shift_cells > 0.0) || level > cells.size()) return true;
  const double moved = (r.T_model_scene.translation() - T_before.translation()).norm();
  return moved <= grid.max_level_shift_cells * cells[level - 1];
}

surfel::RegistrationConfig grid_search_level_config(const GridSearchConfig& grid, const std::vector<double>& cells,
                                                   std::size_t level) {
  surfel::RegistrationConfig cfg = grid.registration;
  cfg.cell_sizes_m = {cells.at(level)};
  if (level + 1 < cells.size()) {
    cfg.lm = grid.coarse_lm;
    cfg.association.neighbourhood = grid.coarse_neighbourhood;
    if (grid.coarse_max_scene_surfels > 0) cfg.max_scene_surfels = grid.coarse_max_scene_surfels;
  } else {
    cfg.association.plane_ratio = grid.fine_plane_ratio;
  }
  return cfg;
}

Eigen::Isometry3d polish_pose(const surfel::SurfelMap& model_surfels, const surfel::SurfelMap& local_surfels,
                              const Eigen::Isometry3d& T_min, const GridSearchConfig& grid,
                              const std::vector<double>& cells, std::size_t level) {
  if (!(grid.polish_plane_balance > 0.0) || level >= cells.size()) return T_min;
  surfel::RegistrationConfig cfg = grid_search_level_config(grid, cells, level);
  cfg.association.plane_ratio = grid.polish_plane_ratio;
  cfg.plane_balance.exponent = grid.polish_plane_balance;
  cfg.max_scene_surfels = grid.polish_max_scene_surfels;
  const surfel::RegistrationResult r =
      surfel::register_surfels(model_surfels, local_surfels, T_min, cfg, surfel::Information::kSkip);
  const double shift = (r.T_model_scene.translation() - T_min.translation()).norm();
  if (!r.converged || !(shift <= grid.polish_max_shift_m)) {
    spdlog::debug("grid search: polish discarded (converged {}, shift {:.3f} m)", r.converged, shift);
    return T_min;
  }
  spdlog::trace("grid search: polish moved the pose {:.3f} m", shift);
  return r.T_model_scene;
}

RefinementResult refine_local_map(const surfel::SurfelMap& model_surfels, const model::HeightMap& height_map,
                                  const LocalMapInput& local, const GridSearchConfig& grid,
                                  const PlausibilityConfig& plaus, const AcceptanceConfig& acc) {
  RefinementResult out;
  out.T_ref = local.T_map_local_init;
  const Stopwatch watch;
  bool any_surfel = false;
  if (local.surfels) {
    for (std::size_t l = 0; l < local.surfels->num_levels(); ++l) any_surfel |= !local.surfels->surfels(l).empty();
  }
  if (!any_surfel) {
    out.reason = "empty filtered local map (no surfels)";
    return out;
  }
  const auto offsets = grid_offsets(grid, local.search_yaw);
  out.n_hypotheses = offsets.size() + local.extra_initial_poses.size();
  // Coarse to fine over the hypotheses: level by level for all hypotheses
  // together, merging those that agree after each coarse level.
  const std::vector<double> cells = grid_search_shared_cells(model_surfels, *local.surfels, grid.registration);
  std::vector<Hypothesis> unique(out.n_hypotheses);
  // At most this many ground points set a hypothesis' height (a stride through them).
  constexpr std::size_t kMaxHeightPoints = 2000;
  tbb::parallel_for(std::size_t(0), offsets.size(), [&](std::size_t i) {
    unique[i].offset = offsets[i];
    unique[i].T_init = apply_offset(local.T_map_local_init, local.center_local, offsets[i]);
    if (local.ground_points_local && !local.ground_points_local->empty()) {
      const auto& g = *local.ground_points_local;
      const std::size_t stride = std::max<std::size_t>(1, g.size() / kMaxHeightPoints);
      std::vector<Eigen::Vector3d> placed;
      placed.reserve(g.size() / stride + 1);
      for (std::size_t k = 0; k < g.size(); k += stride) placed.push_back(unique[i].T_init * g[k].cast<double>());
      if (const auto dz = ground_height_offset(height_map, placed, std::min<int>(local.min_ground_points,
                                                                                 static_cast<int>(placed.size()))))
        unique[i].T_init.translation().z() += *dz;
    }
    unique[i].registration.T_model_scene = unique[i].T_init;
  });
  for (std::size_t j = 0; j < local.extra_initial_poses.size(); ++j) {
    Hypothesis& h = unique[offsets.size() + j];
    h.T_init = local.extra_initial_poses[j];
    h.offset = offset_to(local.T_map_local_init, local.center_local, h.T_init);
    h.registration.T_model_scene = h.T_init;
  }
  const auto level_config = [&](std::size_t li) { return grid_search_level_config(grid, cells, li); };
  for (std::size_t li = 0; li < cells.size(); ++li) {
    const bool finest = li + 1 == cells.size();
    const Stopwatch level_watch;
    const surfel::RegistrationConfig cfg = level_config(li);
    out.n_per_level.push_back(unique.size());
    // The information matrix only of the hypothesis kept (below).
    tbb::parallel_for(std::size_t(0), unique.size(), [&](std::size_t i) {
      surfel::RegistrationResult& acc = unique[i].registration;
      surfel::RegistrationResult r = surfel::register_surfels(model_surfels, *local.surfels, acc.T_model_scene, cfg,
                                                              surfel::Information::kSkip);
      // A skipped level (too few associations) leaves the pose and the result
      // of the previous level, as within one coarse-to-fine registration.
      // So does a level that moved it too far (grid_search_level_kept).
      const bool kept = grid_search_level_kept(grid, cells, li, acc.T_model_scene, r);
      if (!kept && r.iterations > 0 && !r.levels.empty()) r.levels.back().skipped = true;
      r.levels.insert(r.levels.begin(), acc.levels.begin(), acc.levels.end());
      if (!kept) {
        acc.levels = std::move(r.levels);
        return;
      }
      r.iterations += acc.iterations;
      acc = std::move(r);
    });
    (finest ? out.fine_ms : out.coarse_ms) += level_watch.milliseconds();
    if (spdlog::should_log(spdlog::level::trace)) {
      std::size_t iterations = 0;
      for (const Hypothesis& h : unique)
        if (!h.registration.levels.empty()) iterations += std::size_t(h.registration.levels.back().iterations);
      spdlog::trace("grid search: level {} m: {} hypotheses, {} LM iterations, {:.0f} ms", cells[li], unique.size(),
                    iterations, level_watch.milliseconds());
    }
    if (!finest && grid.level_merge_fraction > 0.0)
      unique = grid_search_merge(std::move(unique), grid.level_merge_fraction * cells[li],
                                 grid.coarse_merge_rotation_deg, false);
  }
  unique = grid_search_merge(std::move(unique), grid.merge_translation_m, grid.merge_rotation_deg, true);
  if (unique.empty()) {
    out.reason = "no hypothesis found model surfels to register to (local map outside the model?)";
    out.search_ms = watch.milliseconds();
    return out;
  }
  // [P] III-D: plausibility of every distinct local minimum.
  const double t_score = watch.milliseconds();
  HeightMapBlocks own_blocks;
  if (!local.height_blocks) own_blocks = height_map_blocks(height_map);
  const HeightMapBlocks* blocks = local.height_blocks ? local.height_blocks : &own_blocks;
  // Ranked on a subsample first (GridSearchConfig::rank_point_stride); the
  // close contenders, and always the first-ranked, on all points.
  const auto stride = static_cast<std::size_t>(std::max(grid.rank_point_stride, 1));
  tbb::parallel_for(std::size_t(0), unique.size(), [&](std::size_t i) {
    unique[i].plausibility =
        plausibility_score(height_map, local.scans, unique[i].registration.T_model_scene, plaus, blocks, stride);
  });
  if (stride == 1) {
    for (Hypothesis& h : unique) h.fully_scored = true;
  } else {
    double best_rank = -std::numeric_limits<double>::infinity();
    for (const Hypothesis& h : unique) best_rank = std::max(best_rank, h.plausibility.s_W);
    std::vector<std::size_t> contenders;
    for (std::size_t i = 0; i < unique.size(); ++i)
      if (unique[i].plausibility.s_W >= best_rank - grid.rank_margin) contenders.push_back(i);
    spdlog::trace("grid search: {} of {} minima within {} of the best ranking s_W {:.3f}", contenders.size(),
                  unique.size(), grid.rank_margin, best_rank);
    tbb::parallel_for(std::size_t(0), contenders.size(), [&](std::size_t k) {
      Hypothesis& h = unique[contenders[k]];
      h.plausibility = plausibility_score(height_map, local.scans, h.registration.T_model_scene, plaus, blocks);
      h.fully_scored = true;
    });
  }
  std::stable_sort(unique.begin(), unique.end(), [](const Hypothesis& a, const Hypothesis& b) {
    if (a.fully_scored != b.fully_scored) return a.fully_scored;
    return a.plausibility.s_W > b.plausibility.s_W;
  });
  Hypothesis& best = unique.front();
  // Its information on the finest level its registration used (as within one
  // coarse-to-fine registration: a skipped level keeps the previous one's).
  std::size_t info_level = cells.size();  // none
  for (std::size_t li = cells.size(); li-- > 0;) {
    const auto& levels = best.registration.levels;
    const bool used = std::any_of(levels.begin(), levels.end(), [&](const surfel::LevelResult& l) {
      return !l.skipped && l.cell_size_m == cells[li];
    });
    if (!used) continue;
    best.registration.information =
        surfel::registration_information(model_surfels, *local.surfels, best.registration.T_model_scene,
                                         level_config(li));
    info_level = li;
    break;
  }
  out.T_ref = polish_pose(model_surfels, *local.surfels, best.registration.T_model_scene, grid, cells, info_level);
  out.score = best.plausibility.s_W;
  out.information = best.registration.information;
  out.n_unique = unique.size();
  const double t_slip = watch.milliseconds();
  out.score_ms = t_slip - t_score;
  // Slippage test in both directions ([P] III-D).
  // At the minimum, not at the polished pose: the polish must not decide the acceptance.
  const SlippageResult slip = slippage(model_surfels, *local.surfels, best.registration.T_model_scene,
                                       grid.registration.association, acc.slippage);
  out.kappa_local = slip.kappa_local;
  out.kappa_model = slip.kappa_model;
  out.search_ms = watch.milliseconds();
  out.slippage_ms = out.search_ms - t_slip;
  out.hypotheses = std::move(unique);
  std::string per_level;
  for (std::size_t n : out.n_per_level) per_level += (per_level.empty() ? "" : "/") + std::to_string(n);
  spdlog::debug("grid search: {} hypotheses, per level {}, {} distinct; coarse {:.0f} ms, fine {:.0f} ms, "
                "s_W {:.0f} ms, slippage {:.0f} ms",
                out.n_hypotheses, per_level, out.n_unique, out.coarse_ms, out.fine_ms,
                out.score_ms, out.slippage_ms);

  if (!(out.kappa_local < acc.tau) || !(out.kappa_model < acc.tau)) {
    out.reason = "slippage: kappa local->model " + std::to_string(out.kappa_local) + ", model->local " +
                 std::to_string(out.kappa_model) + " (tau " + std::to_string(acc.tau) + ")";
  } else if (!(out.score > acc.gamma)) {
    out.reason = "implausible: s_W " + std::to_string(out.score) + " <= gamma " + std::to_string(acc.gamma);
  } else {
    out.accepted = true;
  }
  return out;
}

}  // namespace georeg::georef
