#include "georeg/georef/slippage.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace georeg::georef {

namespace {

int level_with_cell(const surfel::SurfelMap& map, double cell) {
  for (std::size_t l = 0; l < map.num_levels(); ++l) {
    if (std::abs(map.cell_size(l) - cell) < 1e-9) return static_cast<int>(l);
  }
  return -1;
}

}  // namespace

Eigen::Matrix3d translational_constraint(const std::vector<surfel::Surfel>& scene, const surfel::SurfelMap& model,
                                         std::size_t level, const Eigen::Isometry3d& T,
                                         const surfel::AssociationConfig& association, double min_planarity) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  const auto pairs = surfel::associate(scene, model, level, T, association);
  const Eigen::Matrix3d R = T.linear();
  const auto& ms = model.surfels(level);
  for (const auto& a : pairs) {
    const auto& m = ms[a.model];
    const auto& s = scene[a.scene];
    if (m.planarity < min_planarity || s.planarity < min_planarity) continue;
    const Eigen::Vector3d& n = m.normal;
    const double var = n.dot((m.cov_reg + R * s.cov_reg * R.transpose()) * n);
    if (!(var > 0.0)) continue;
    S += a.weight * n * n.transpose() / var;
  }
  return S;
}

double condition_number(const Eigen::Matrix3d& S) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = es.eigenvalues();
  const double inf = std::numeric_limits<double>::infinity();
  if (!(ev(2) > 0.0) || ev(0) <= 1e-12 * ev(2)) return inf;
  return ev(2) / ev(0);
}

SlippageResult slippage(const surfel::SurfelMap& model, const surfel::SurfelMap& local,
                        const Eigen::Isometry3d& T_map_local, const surfel::AssociationConfig& association_in,
                        const SlippageConfig& cfg) {
  // The pairs as [P] forms them, the model taken as exact: model_sigma_m is a
  // property of the model, but the model → local direction below registers
  // the model against the local map, and τ was chosen without it (with it a
  // roof-dominated NRW map 0.53 m off passed τ).
  surfel::AssociationConfig association = association_in;
  association.model_sigma_m = 0.0;
  SlippageResult r;
  Eigen::Matrix3d S_model = Eigen::Matrix3d::Zero();
  // Every level both maps share contributes (a sparse local map may have no
  // wall surfel at the finest level, but has them at coarser ones).
  for (std::size_t lm = 0; lm < model.num_levels(); ++lm) {
    const int other = level_with_cell(local, model.cell_size(lm));
    if (other < 0) continue;
    const auto ll = static_cast<std::size_t>(other);
    // Local map → model.
    r.S_local += translational_constraint(local.surfels(ll), model, lm, T_map_local, association,
                                          cfg.min_planarity);
    // Model → local map: the model surfels around the local map.
    Eigen::AlignedBox3d box;
    for (const auto& s : local.surfels(ll)) box.extend(T_map_local * s.mean);
    if (box.isEmpty()) continue;
    box.min().array() -= cfg.crop_margin_m;
    box.max().array() += cfg.crop_margin_m;
    std::vector<surfel::Surfel> scene;
    for (const auto& s : model.surfels(lm)) {
      if (box.contains(s.mean)) scene.push_back(s);
    }
    // Normals of the local surfels are in the local frame: rotate S to map axes.
    const Eigen::Matrix3d R = T_map_local.linear();
    S_model += R * translational_constraint(scene, local, ll, T_map_local.inverse(), association,
                                            cfg.min_planarity) *
               R.transpose();
  }
  r.kappa_local = condition_number(r.S_local);
  r.kappa_model = condition_number(S_model);
  return r;
}

}  // namespace georeg::georef
