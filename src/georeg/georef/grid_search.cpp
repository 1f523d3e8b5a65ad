#include "georeg/georef/grid_search.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "georeg/common/log.h"
#include "georeg/surfel/result.h"

namespace georeg::georef {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

double rotation_angle(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle();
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
  out.n_hypotheses = offsets.size();
  std::vector<Hypothesis> hyps(offsets.size());
  tbb::parallel_for(std::size_t(0), offsets.size(), [&](std::size_t i) {
    Hypothesis& h = hyps[i];
    h.offset = offsets[i];
    h.T_init = apply_offset(local.T_map_local_init, local.center_local, offsets[i]);
    h.registration = surfel::register_surfels(model_surfels, *local.surfels, h.T_init, grid.registration);
  });
  // Merge hypotheses that converged to the same pose (deterministic: grid order).
  std::vector<Hypothesis> unique;
  for (auto& h : hyps) {
    if (h.registration.num_associations == 0) continue;
    bool merged = false;
    for (auto& u : unique) {
      const Eigen::Isometry3d& A = u.registration.T_model_scene;
      const Eigen::Isometry3d& B = h.registration.T_model_scene;
      if ((A.translation() - B.translation()).norm() < grid.merge_translation_m &&
          rotation_angle(A.linear().transpose() * B.linear()) < grid.merge_rotation_deg * kDegToRad) {
        ++u.merged;
        if (h.registration.final_cost < u.registration.final_cost) {
          const int m = u.merged;
          u = h;
          u.merged = m;
        }
        merged = true;
        break;
      }
    }
    if (!merged) unique.push_back(h);
  }
  if (unique.empty()) {
    out.reason = "no hypothesis found model surfels to register to (local map outside the model?)";
    out.search_ms = watch.milliseconds();
    return out;
  }
  // [P] III-D: plausibility of every distinct local minimum.
  tbb::parallel_for(std::size_t(0), unique.size(), [&](std::size_t i) {
    unique[i].plausibility =
        plausibility_score(height_map, local.scans, unique[i].registration.T_model_scene, plaus);
  });
  std::stable_sort(unique.begin(), unique.end(), [](const Hypothesis& a, const Hypothesis& b) {
    return a.plausibility.s_W > b.plausibility.s_W;
  });
  const Hypothesis& best = unique.front();
  out.T_ref = best.registration.T_model_scene;
  out.score = best.plausibility.s_W;
  out.information = best.registration.information;
  out.n_unique = unique.size();
  // Slippage test in both directions ([P] III-D).
  const SlippageResult slip =
      slippage(model_surfels, *local.surfels, out.T_ref, grid.registration.association, acc.slippage);
  out.kappa_local = slip.kappa_local;
  out.kappa_model = slip.kappa_model;
  out.search_ms = watch.milliseconds();
  out.hypotheses = std::move(unique);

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
