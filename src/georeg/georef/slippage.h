#pragma once
// Slippage test ([P] III-D): "we compute the covariance's condition numbers
// from model surfel map to local surfel map and vice versa to detect possible
// slippage of the translation components during registration".
//
// The translational information is taken from the plane normals of the
// associated surfels (geometric stability, as for point-to-plane ICP):
//   S = sum_j w_j n_j n_j^T / (n_j^T (Sigma_m + R Sigma_s R^T) n_j)
// over associations j with planar model surfels (n_j: model surfel normal,
// map frame). kappa = lambda_max(S) / lambda_min(S); the translational
// covariance is S^-1, with the same condition number. A map seeing only
// ground has rank(S) = 1, a corridor rank 2: kappa = +inf.
// Why not the surfel cost's own H: its mean-to-mean residual also "constrains"
// in-plane directions by the cell discretisation (a plane's cell means move
// with the grid, not with the plane), which hides slippage.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "georeg/surfel/association.h"
#include "georeg/surfel/surfel_map.h"

namespace georeg::georef {

struct SlippageConfig {
  double min_planarity = 0.5;   ///< surfels less planar than this have no usable normal
  double crop_margin_m = 2.0;   ///< model surfels within the local map's box + margin are tested back [m]
};
template <class V>
void describe(V& v, SlippageConfig& c) {
  v.field("min_planarity", c.min_planarity, "surfels below this planarity are ignored by the slippage test")
      .range(0.0, 1.0);
  v.field("crop_margin_m", c.crop_margin_m,
          "model surfels within the local map's box plus this margin are associated back [m]")
      .range(0.0, 1000.0);
}

/// S of `scene` (scene frame) associated to model.surfels(level) at T_model_scene (model frame axes).
Eigen::Matrix3d translational_constraint(const std::vector<surfel::Surfel>& scene, const surfel::SurfelMap& model,
                                         std::size_t model_level, const Eigen::Isometry3d& T_model_scene,
                                         const surfel::AssociationConfig& association, double min_planarity);

/// lambda_max / lambda_min of a symmetric PSD 3x3 matrix; +inf when rank-deficient.
double condition_number(const Eigen::Matrix3d& S);

struct SlippageResult {
  double kappa_local = 0.0;  ///< local map → model
  double kappa_model = 0.0;  ///< model → local map
  Eigen::Matrix3d S_local = Eigen::Matrix3d::Zero();  ///< translational information, map-frame axes
};

/// Both directions, summed over every level the two maps share.
/// The association's model_sigma_m is ignored (the model taken as exact, as τ was chosen).
SlippageResult slippage(const surfel::SurfelMap& model, const surfel::SurfelMap& local,
                        const Eigen::Isometry3d& T_map_local, const surfel::AssociationConfig& association,
                        const SlippageConfig& config);

}  // namespace georeg::georef
