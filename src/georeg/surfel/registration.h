#pragma once
// Registration of one pose between two surfel maps, coarse to fine (MARS;
// [P] III-C: local map W → model, and local map → local map for relative
// constraints [P] III-E).
//
//   T_model_scene maps scene-frame points into the model frame.
//   For every level present in both maps (same cell size), coarse → fine:
//   optimize_level() (optimizer.h) starting from the previous level's pose.
//   The finest level that was not skipped gives the result: the information
//   matrix (result.h) at the final pose from its last association set, either
//   geometric (default) or the D2D cost's Gauss-Newton H.
#include <Eigen/Geometry>

#include <vector>

#include "georeg/surfel/association.h"
#include "georeg/surfel/optimizer.h"
#include "georeg/surfel/result.h"
#include "georeg/surfel/robust_kernel.h"
#include "georeg/surfel/surfel_map.h"

namespace georeg::surfel {

struct RegistrationConfig {
  AssociationConfig association;
  RobustKernelConfig kernel;
  LevenbergMarquardtConfig lm;
  /// Plane balancing of the LM's pairs (plane_balance.h; off by default). The
  /// information matrix is computed from the pairs as associated.
  PlaneBalanceConfig plane_balance;
  /// Cell sizes to use, coarse → fine; empty = every level the two maps share.
  std::vector<double> cell_sizes_m;
  /// A level with fewer associations is skipped (does not move T).
  int min_associations = 20;
  /// Register at most this many scene surfels per level (an even stride
  /// through them; 0 = all). The information matrix is still computed from
  /// every scene surfel at the final pose.
  int max_scene_surfels = 0;
  /// register_points_to_surfels: isotropic point covariance σ² I [m].
  double point_sigma_m = 0.02;
  /// Information matrix: geometric (default; surfel normals only, see
  /// reduction.h geometric_information) or the plain D2D cost Hessian.
  bool geometric_information = true;
  /// Geometric information: a surfel is planar when λ0 ≤ ratio · λ1 ...
  double information_normal_ratio = 0.1;
  /// ... and a pair observes one plane when the normals agree within this [deg].
  double information_max_normal_angle_deg = 10.0;
};

template <class V>
void describe(V& v, RegistrationConfig& c) {
  v.section("association", c.association, "scene-model surfel association");
  v.section("kernel", c.kernel, "robust kernel");
  v.section("lm", c.lm, "Levenberg-Marquardt per level");
  v.section("plane_balance", c.plane_balance,
            "plane balancing of the pose estimate: every model plane counts about the same (off by default)");
  v.field("cell_sizes_m", c.cell_sizes_m,
          "levels (cell sizes [m]) to register on, coarse to fine; empty = all shared levels");
  v.field("min_associations", c.min_associations,
          "levels with fewer scene-model pairs are skipped").range(1, 1000000000);
  v.field("max_scene_surfels", c.max_scene_surfels,
          "register at most this many scene surfels per level (even stride; 0 = all); the information "
          "matrix uses all of them").range(0, 1000000000);
  v.field("point_sigma_m", c.point_sigma_m,
          "point-to-surfel registration: isotropic point noise sigma [m]").range(1e-6, 10.0);
  v.field("geometric_information", c.geometric_information,
          "information matrix from the model surfel normals only (point-to-plane; the in-plane "
          "D2D terms are grid artefacts); false = Gauss-Newton Hessian of the D2D cost");
  v.field("information_normal_ratio", c.information_normal_ratio,
          "geometric information: a surfel is planar when lambda0 <= ratio * lambda1")
      .range(0.0, 1.0);
  v.field("information_max_normal_angle_deg", c.information_max_normal_angle_deg,
          "geometric information: a pair of planar surfels observes one plane when their "
          "normals agree within this angle [deg]").range(0.0, 90.0);
}

/// Whether a registration also computes its information matrix. A search
/// that registers many hypotheses and keeps one (the grid search, [P] III-C)
/// skips it and asks registration_information() for the one it keeps.
enum class Information { kCompute, kSkip };

/// Registers `scene` (its own frame) against `model`; both must be finalized.
/// Empty maps / no shared level / too few associations → converged = false,
/// T = T_init, zero information (no exception). With Information::kSkip the
/// result's information stays zero.
RegistrationResult register_surfels(const SurfelMap& model, const SurfelMap& scene,
                                    const Eigen::Isometry3d& T_model_scene_init,
                                    const RegistrationConfig& config = {},
                                    Information information = Information::kCompute);

/// The information matrix of `scene` against `model` at the pose
/// T_model_scene, on the finest level of config.cell_sizes_m that both maps
/// have (every shared level when empty): every scene surfel associated at T —
/// what register_surfels reports for a registration of a scene subsample
/// (max_scene_surfels) that ends at T. Zero when no level is shared.
Matrix6d registration_information(const SurfelMap& model, const SurfelMap& scene,
                                  const Eigen::Isometry3d& T_model_scene, const RegistrationConfig& config = {});

/// Registers raw points (scene frame; NaN points skipped) against `model`:
/// each point acts as a scene surfel with covariance point_sigma_m² I, at
/// every model level used (coarse → fine).
RegistrationResult register_points_to_surfels(const SurfelMap& model,
                                              const std::vector<Eigen::Vector3f>& points,
                                              const Eigen::Isometry3d& T_model_scene_init,
                                              const RegistrationConfig& config = {});

}  // namespace georeg::surfel
