#pragma once
// Association of scene surfels with model surfels of the same level (MARS).
//
// For a scene surfel s (mean μ_s in the scene frame) the candidates are the
// model surfels m_j in the cell containing T·μ_s and its 26 neighbours
// (or, with Neighbourhood::kCells8, the 2×2×2 block of cells nearest to T·μ_s).
//   soft (default, MARS / Droeschel & Behnke GMM): every candidate with its
//     responsibility w_j = N(r_j; 0, C_j) / Σ_k N(r_k; 0, C_k),
//     r_j = T·μ_s − μ_j, C_j = Σ_j + R Σ_s Rᵀ [+ σ_model² n_j n_jᵀ] (E-step of an EM over a Gaussian
//     mixture); candidates with w_j < min_responsibility are dropped.
//   hard: only the candidate of largest likelihood N(r_j; 0, C_j), w = 1.
// Scene surfels without candidates produce no association.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "georeg/surfel/surfel_map.h"

namespace georeg::surfel {

enum class AssociationType { kSoft, kHard };

constexpr auto enum_entries(AssociationType) {
  return std::array{std::pair{AssociationType::kSoft, "soft"},
                    std::pair{AssociationType::kHard, "hard"}};
}

struct AssociationConfig {
  AssociationType type = AssociationType::kSoft;
  Neighbourhood neighbourhood = Neighbourhood::kCells27;
  double min_responsibility = 0.02;
  /// Point-to-plane weighting: for a planar model surfel (λ0 ≤ plane_ratio · λ1)
  /// the factor weight is W = n nᵀ / (nᵀ C n) (normal distance only) instead of
  /// C⁻¹; the responsibilities still use C. 0 = off (plain D2D).
  double plane_ratio = 0.0;
  /// Position accuracy of the model surfaces along their normals [m]: C gains
  /// σ² n_m n_mᵀ (n_m the model surfel's normal). A georeferenced model's
  /// facades sit decimetres off the real walls (LoD2 from cadastre footprints;
  /// the simulator's ±0.1–0.3 m); without this term a facade 0.2 m off is
  /// ~8σ away and the robust kernel fits the best-supported facades instead of
  /// the mean of all. 0 = off (scene-to-scene registration: odometry, d_r).
  double model_sigma_m = 0.0;
};

/// Hard association with the most likely of the 2×2×2 nearest model cells:
/// the fast choice when the start is already inside the basin (odometry,
/// grid-search hypotheses), see their defaults.
inline AssociationConfig hard_nearest_cells() {
  AssociationConfig c;
  c.type = AssociationType::kHard;
  c.neighbourhood = Neighbourhood::kCells8;
  return c;
}

template <class V>
void describe(V& v, AssociationConfig& c) {
  v.field("type", c.type,
          "soft: Gaussian-mixture responsibilities over the 3x3x3 model neighbourhood (MARS); "
          "hard: most likely model surfel only");
  v.field("neighbourhood", c.neighbourhood,
          "candidate model cells: cells27 = containing cell + 26 neighbours (MARS), cells8 = "
          "nearest 2x2x2 block (about 3x faster)");
  v.field("min_responsibility", c.min_responsibility,
          "soft association: drop mixture components with responsibility below this")
      .range(0.0, 1.0);
  v.field("plane_ratio", c.plane_ratio,
          "point-to-plane weighting of planar model surfels (lambda0 <= ratio * lambda1): only the "
          "normal distance counts (the in-plane offset of two cell means is a sampling artefact); 0 = D2D")
      .range(0.0, 1.0);
  v.field("model_sigma_m", c.model_sigma_m,
          "position accuracy of the model surfaces along their normals [m]: added (squared) to the pair "
          "covariance along the model surfel's normal, so that decimetre facade errors are not treated as "
          "outliers by the robust kernel; 0 = off (scene-to-scene)")
      .range(0.0, 100.0);
}

/// One scene-surfel ↔ model-surfel pair.
struct Association {
  std::uint32_t scene = 0;  ///< index into the scene surfel list
  std::uint32_t model = 0;  ///< index into model.surfels(level)
  double weight = 1.0;      ///< responsibility w_j (1 for hard association)
  Eigen::Matrix3d W;        ///< (Σ_m + R Σ_s Rᵀ)⁻¹ at association time (fixed while optimising),
                            ///< or n nᵀ / (nᵀ C n) with plane_ratio
};

/// Associates `scene` (scene frame; uses mean and cov_reg) with model.surfels(model_level)
/// at pose T_model_scene. Deterministic; parallel (TBB) over scene surfels.
std::vector<Association> associate(const std::vector<Surfel>& scene, const SurfelMap& model,
                                   std::size_t model_level, const Eigen::Isometry3d& T_model_scene,
                                   const AssociationConfig& config);

}  // namespace georeg::surfel
