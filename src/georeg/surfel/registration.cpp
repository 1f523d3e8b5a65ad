#include "georeg/surfel/registration.h"

#include <cmath>
#include <stdexcept>

#include "georeg/surfel/association.h"
#include "georeg/surfel/reduction.h"


namespace georeg::surfel {
namespace {

constexpr double kCellTol = 1e-9;  // relative tolerance when matching cell sizes
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::ptrdiff_t find_level(const SurfelMap& m, double cell) {
  for (std::size_t l = 0; l < m.num_levels(); ++l)
    if (std::abs(m.cell_size(l) - cell) <= kCellTol * cell) return static_cast<std::ptrdiff_t>(l);
  return -1;
}

struct LevelPair {
  std::size_t model, scene;
  double cell;
};

// Levels to use: config.cell_sizes_m (in that order) or the model's levels,
// kept when `has_scene(cell)` says the scene has that level.
template <class HasScene>
std::vector<LevelPair> level_pairs(const SurfelMap& model, const RegistrationConfig& cfg,
                                   HasScene&& scene_level) {
  std::vector<double> cells = cfg.cell_sizes_m;
  if (cells.empty())
    for (std::size_t l = 0; l < model.num_levels(); ++l) cells.push_back(model.cell_size(l));
  std::vector<LevelPair> out;
  for (double c : cells) {
    const std::ptrdiff_t lm = find_level(model, c);
    const std::ptrdiff_t ls = scene_level(c);
    if (lm >= 0 && ls >= 0)
      out.push_back({static_cast<std::size_t>(lm), static_cast<std::size_t>(ls), c});
  }
  return out;
}

/// Information of `scene` at T on level pair p: from `associations` (the last
/// set of the optimisation) and its cost Hessian H, or, when they are null,
/// from every scene surfel associated at T (the D2D Hessian formed only when
/// it is the information asked for).
Matrix6d information_at(const SurfelMap& model, const LevelPair& p, const std::vector<Surfel>& scene,
                        const Eigen::Isometry3d& T, const RegistrationConfig& cfg, bool scene_has_shape,
                        const std::vector<Association>* associations, const Matrix6d* H) {
  const auto& ms = model.surfels(p.model);
  const auto geometric = [&](const std::vector<Association>& a) {
    return geometric_information(scene, ms, a, T, cfg.kernel, cfg.information_normal_ratio,
                                 cfg.information_max_normal_angle_deg * kDegToRad, scene_has_shape);
  };
  if (associations != nullptr) return cfg.geometric_information ? geometric(*associations) : *H;
  const std::vector<Association> own = associate(scene, model, p.model, T, cfg.association);
  return cfg.geometric_information ? geometric(own) : linearize(scene, ms, own, T, cfg.kernel).H;
}

template <class SceneOf>
RegistrationResult run(const SurfelMap& model, const std::vector<LevelPair>& pairs,
                       const Eigen::Isometry3d& T_init, const RegistrationConfig& cfg,
                       bool scene_has_shape, Information information, SceneOf&& scene_of) {
  if (model.dirty())
    throw std::invalid_argument("register_surfels: model map has points added after finalize()");
  RegistrationResult res;
  res.T_model_scene = T_init;
  const auto min_assoc = static_cast<std::size_t>(std::max(cfg.min_associations, 1));
  LevelOptimization finest;  // of the finest level that was not skipped
  std::size_t finest_pair = 0;
  std::vector<Surfel> strided;  // RegistrationConfig::max_scene_surfels
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::vector<Surfel>& all = scene_of(pairs[i].scene);
    const auto max_n = static_cast<std::size_t>(cfg.max_scene_surfels);
    const bool subsample = max_n > 0 && all.size() > max_n;
    if (subsample) {
      strided.clear();
      const double stride = double(all.size()) / double(max_n);
      for (std::size_t k = 0; k < max_n; ++k) strided.push_back(all[static_cast<std::size_t>(double(k) * stride)]);
    }
    const auto& scene = subsample ? strided : all;
    LevelOptimization lo = optimize_level(scene, model, pairs[i].model, res.T_model_scene,
                                                cfg.association, cfg.kernel, cfg.lm, min_assoc, cfg.plane_balance);
    LevelResult lr;
    lr.cell_size_m = pairs[i].cell;
    lr.scene_surfels = scene.size();
    lr.associations = lo.associations;
    lr.iterations = lo.iterations;
    lr.cost = lo.cost;
    lr.converged = lo.converged;
    lr.skipped = lo.iterations == 0;
    res.levels.push_back(lr);
    res.iterations += lo.iterations;
    if (!lr.skipped) {  // the finest level used defines the result
      res.T_model_scene = lo.T_model_scene;
      res.converged = lo.converged;
      res.final_cost = lo.cost;
      res.num_associations = lo.associations;
      finest = std::move(lo);
      finest_pair = i;
    }
  }
  if (finest.iterations > 0 && information == Information::kCompute) {
    const LevelPair& p = pairs[finest_pair];
    const auto max_n = static_cast<std::size_t>(cfg.max_scene_surfels);
    // Registered on a subsample: the information from every scene surfel at the optimum.
    const bool all_surfels = max_n > 0 && scene_of(p.scene).size() > max_n;
    res.information = information_at(model, p, scene_of(p.scene), finest.T_model_scene, cfg, scene_has_shape,
                                      all_surfels ? nullptr : &finest.final_associations, &finest.H);
  }
  return res;
}

}  // namespace

RegistrationResult register_surfels(const SurfelMap& model, const SurfelMap& scene,
                                    const Eigen::Isometry3d& T_init, const RegistrationConfig& cfg,
                                    Information information) {
  if (scene.dirty())
    throw std::invalid_argument("register_surfels: scene map has points added after finalize()");
  const auto pairs = level_pairs(model, cfg, [&](double c) { return find_level(scene, c); });
  return run(model, pairs, T_init, cfg, true, information,
             [&](std::size_t l) -> const std::vector<Surfel>& { return scene.surfels(l); });
}

Matrix6d registration_information(const SurfelMap& model, const SurfelMap& scene,
                                  const Eigen::Isometry3d& T_model_scene, const RegistrationConfig& cfg) {
  if (model.dirty() || scene.dirty())
    throw std::invalid_argument("registration_information: a map has points added after finalize()");
  const auto pairs = level_pairs(model, cfg, [&](double c) { return find_level(scene, c); });
  if (pairs.empty()) return Matrix6d::Zero();
  return information_at(model, pairs.back(), scene.surfels(pairs.back().scene), T_model_scene, cfg, true, nullptr,
                        nullptr);  // every scene surfel associated at T
}

RegistrationResult register_points_to_surfels(const SurfelMap& model,
                                              const std::vector<Eigen::Vector3f>& points,
                                              const Eigen::Isometry3d& T_init,
                                              const RegistrationConfig& cfg) {
  std::vector<Surfel> pseudo;
  pseudo.reserve(points.size());
  const double s2 = cfg.point_sigma_m * cfg.point_sigma_m;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    Surfel s;
    s.mean = p.cast<double>();
    s.cov = s.cov_reg = s2 * Eigen::Matrix3d::Identity();
    s.eigenvalues = Eigen::Vector3d::Constant(s2);
    s.count = 1;
    pseudo.push_back(s);
  }
  const auto pairs = level_pairs(model, cfg, [](double) { return std::ptrdiff_t{0}; });
  return run(model, pairs, T_init, cfg, false, Information::kCompute,
             [&](std::size_t) -> const std::vector<Surfel>& { return pseudo; });
}

}  // namespace georeg::surfel
