#pragma once
// Grid search over the coarse horizontal GNSS offset (and yaw without a
// magnetometer), registration of the local map against the model from every
// offset, plausibility check and slippage test ([P] III-C, III-D).
//
//   for every offset (dx, dy[, dyaw]) on a square grid of step s inside radius R:
//     T_hyp = shift(dx, dy) · yaw(dyaw about the local map centre) · T_map_local_init
//     T_conv = register(model surfels ← local surfels, T_hyp)          [P] III-C (MARS)
//   merge hypotheses that converged to the same pose
//   s_W(T_conv) on the model height map                                [P] III-D eq. (4)
//   best = argmax s_W; kappa_local (local → model) and kappa_model (model → local)
//   accept T_ref = best when kappa_local < tau, kappa_model < tau and s_W > gamma
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "georeg/georef/initial_pose.h"
#include "georeg/georef/plausibility.h"
#include "georeg/georef/slippage.h"
#include "georeg/model/height_map.h"
#include "georeg/surfel/registration.h"
#include "georeg/surfel/surfel_map.h"

namespace georeg::georef {

enum class YawSearch { kAuto, kOn, kOff };
constexpr auto enum_entries(YawSearch) {
  return std::array{std::pair{YawSearch::kAuto, "auto"}, std::pair{YawSearch::kOn, "on"},
                    std::pair{YawSearch::kOff, "off"}};
}

/// Coarse-level LM of the grid search: steps below 1 % of the cell (4 cm at
/// 4 m) or a cost change below 1e-4 end the level.
inline surfel::LevenbergMarquardtConfig grid_search_default_coarse_lm() {
  surfel::LevenbergMarquardtConfig c;
  c.step_tolerance_translation = 0.01;
  c.step_tolerance_rotation_rad_per_m = 1e-3;
  c.min_relative_cost_change = 1e-4;
  return c;
}

/// Registration of one hypothesis: hard association with the 2×2×2 nearest
/// model cells. Measured on the campus and canyon flights (26 + 23 local maps):
/// the same accepted maps, the same 0 false accepts, RMSE within 0.01 m of
/// MARS' soft association over 27 cells, at 1/3.7 of the search time. At most
/// 1000 scene surfels per level (of ~8 600 at 1 m on campus): one registration
/// 38 → 10 ms, the same basin (83 % of 60 trials) and the same canyon
/// acceptance (20 of 23, 0 false accepts).
///
/// The model's facades are taken as accurate to σ = 0.2 m along their normals
/// (surfel::AssociationConfig::model_sigma_m; LoD2 footprints come from the
/// cadastre, the simulator offsets each facade by ±0.1–0.3 m): with 0 the
/// Cauchy kernel treats a facade 0.2 m off as an outlier and the pose follows
/// the best-supported facades. Accepted RMSE 0.240 → 0.156 m (campus, 26/26)
/// and 0.247 → 0.146 m (canyon, 19 instead of 20 of 23), 0 false accepts;
/// 0.1 / 0.25 / 0.4 m: 0.172 / 0.163 / 0.194 m on campus (docs/georef_sensitivity.md).
inline surfel::RegistrationConfig grid_search_default_registration() {
  surfel::RegistrationConfig c;
  c.max_scene_surfels = 1000;
  c.association = surfel::hard_nearest_cells();
  c.association.model_sigma_m = 0.2;
  return c;
}

struct GridSearchConfig {
  double radius_m = 8.0;            ///< R: search radius [m] ([P] III-C; the paper times 8 m)
  double step_m = 2.0;              ///< s: grid step [m] ([P] III-C: "e.g. 2 m"; timed with 4 m)
  YawSearch yaw_search = YawSearch::kAuto;  ///< auto: only without a magnetometer ([P] III-C)
  double yaw_range_deg = 180.0;     ///< yaw offsets in [-range, range) [deg]
  double yaw_step_deg = 15.0;       ///< yaw offset step [deg]
  double merge_translation_m = 0.1; ///< converged poses closer than this ... [m]
  double merge_rotation_deg = 0.5;  ///< ... and this are one hypothesis [deg]
  /// Coarse to fine over the hypotheses: the registration runs level by
  /// level (coarse → fine) for all hypotheses together, and after every level
  /// but the finest, hypotheses whose poses agree within
  /// level_merge_fraction × cell size (and coarse_merge_rotation_deg) are
  /// merged, so that the finer, more expensive levels run only on the distinct
  /// survivors (0 = no merging before the end: every hypothesis runs every level).
  /// Campus flight: 0.1 (0.4 m at 4 m) lost the best basin in 3 of 28 local
  /// maps; 0.02 gives the same poses and s_W as no merging (docs/georef_sensitivity.md).
  double level_merge_fraction = 0.02;
  double coarse_merge_rotation_deg = 1.0;
  /// LM of the coarse levels: they only have to bring a hypothesis into the
  /// basin of the next finer level (the finest level uses registration.lm).
  surfel::LevenbergMarquardtConfig coarse_lm = grid_search_default_coarse_lm();
  /// Candidate cells of the coarse levels (the finest uses registration.association).
  surfel::Neighbourhood coarse_neighbourhood = surfel::Neighbourhood::kCells8;
  /// Finest level: point-to-plane weighting of planar model surfels
  /// (surfel::AssociationConfig::plane_ratio; 0 = D2D as on the coarse levels).
  /// D2D's in-plane terms (a plane's cell means move with the grid, not with
  /// the plane) leave small local minima along weakly constrained directions:
  /// on the NRW tile's suburban maps one hypothesis came back to the
  /// registration from the true pose in 74 % / 87 % of 400 trials (≤ 1.5 m,
  /// 5°) with 0, in 98 % / 100 % with 0.05 (with max_level_shift_cells), in 15
  /// instead of 22 iterations; refined poses as accurate (docs/results.md).
  double fine_plane_ratio = 0.05;
  /// A finer level that moves the pose by more than this many cells of the
  /// previous (coarser) level is dropped: that level's result, not the coarse
  /// one's, is then the outlier (e.g. a sparse map whose finest-level pairs are
  /// all walls, letting point-to-plane slide along them: the georef tests' toy
  /// scene slid 3.7 m from the true pose without this). 0 = no limit.
  double max_level_shift_cells = 2.0;
  /// Polish of the kept pose (beyond [P]): after s_W has picked the best
  /// minimum, one more finest-level registration from it in which every model
  /// plane counts about the same (surfel::PlaneBalanceConfig::exponent α) and
  /// planar model surfels weigh only the normal distance (plane ratio), so the
  /// pose averages the facades' own errors instead of following the largest
  /// (plane_balance.h). s_W, κ and the information stay those of the minimum
  /// (acceptance is unchanged); a polish that does not converge or moves the
  /// pose more than polish_max_shift_m keeps the minimum. α = 0: no polish.
  double polish_plane_balance = 0.75;
  double polish_plane_ratio = 0.1;
  double polish_max_shift_m = 0.5;
  int polish_max_scene_surfels = 0;  ///< scene surfels of the polish (0 = all of the finest level)
  /// Scene surfels registered per coarse level (0 = registration.max_scene_surfels).
  /// The coarse levels only bring a hypothesis into the finest level's basin:
  /// on the campus / canyon flights 500 (of ~900 at 4 m, ~3 000 at 2 m) gives
  /// the same accepted maps (26/26, 20/23), RMSE within 3 mm and 0 false
  /// accepts as 1000, at 0.72 / 0.86 of the median search time; 250 the same again.
  int coarse_max_scene_surfels = 500;
  /// s_W of the distinct minima in two rounds: all ranked on every
  /// rank_point_stride-th scoring point of each scan, then those within
  /// rank_margin of the best ranking score scored on all of them; the best
  /// full score wins. An eighth of ~1000 points per scan estimates s_W to
  /// ~±0.007 on a 26-scan local map (c_p has σ ≲ 0.4), 7× below the margin.
  /// Campus / canyon flights: strides 1, 4 and 8 accept the same maps at the
  /// same poses; the median search falls 280 → 141 → 96 ms (campus). 1 = every
  /// minimum scored on all points.
  int rank_point_stride = 8;
  double rank_margin = 0.05;
  surfel::RegistrationConfig registration = grid_search_default_registration();
};
template <class V>
void describe(V& v, GridSearchConfig& c) {
  v.field("radius_m", c.radius_m, "grid search radius R [m] ([P] III-C)").range(0.0, 1000.0);
  v.field("step_m", c.step_m, "grid step s [m] ([P] III-C)").range(0.01, 1000.0);
  v.field("yaw_search", c.yaw_search, "search yaw offsets too: auto (without magnetometer), on, off");
  v.field("yaw_range_deg", c.yaw_range_deg, "yaw offsets in [-range, range) [deg]").range(0.0, 180.0);
  v.field("yaw_step_deg", c.yaw_step_deg, "yaw offset step [deg]").range(0.1, 360.0);
  v.field("merge_translation_m", c.merge_translation_m,
          "hypotheses converged closer than this are merged [m]").range(0.0, 100.0);
  v.field("merge_rotation_deg", c.merge_rotation_deg,
          "... and closer than this in rotation [deg]").range(0.0, 180.0);
  v.field("level_merge_fraction", c.level_merge_fraction,
          "after each coarse registration level, hypotheses closer than this times the cell size are merged "
          "(only distinct ones run the finer levels; 0 = merge only at the end)").range(0.0, 10.0);
  v.field("coarse_merge_rotation_deg", c.coarse_merge_rotation_deg,
          "... and closer than this in rotation [deg]").range(0.0, 180.0);
  v.section("coarse_lm", c.coarse_lm,
            "Levenberg-Marquardt of the coarse levels (only has to reach the next level's basin)");
  v.field("coarse_neighbourhood", c.coarse_neighbourhood,
          "candidate model cells on the coarse levels: cells27 (MARS) or cells8 (nearest 2x2x2, ~3x faster, finds other local minima)");
  v.field("max_level_shift_cells", c.max_level_shift_cells,
          "a finer level moving the pose by more than this many cells of the previous level is dropped (0 = no limit)")
      .range(0.0, 1e6);
  v.field("fine_plane_ratio", c.fine_plane_ratio,
          "finest level: only the normal distance to planar model surfels (lambda0 <= ratio * lambda1) "
          "counts; 0 = D2D").range(0.0, 1.0);
  v.field("polish_plane_balance", c.polish_plane_balance,
          "polish of the kept pose: plane balancing exponent alpha of one more finest-level registration (pairs of "
          "one model plane scaled by (mean plane weight / its weight)^alpha; 0 = no polish); s_W, kappa and the "
          "information stay those of the minimum").range(0.0, 2.0);
  v.field("polish_plane_ratio", c.polish_plane_ratio,
          "polish: only the normal distance to planar model surfels (lambda0 <= ratio * lambda1) counts (0 = D2D)")
      .range(0.0, 1.0);
  v.field("polish_max_scene_surfels", c.polish_max_scene_surfels,
          "polish: register at most this many scene surfels (even stride; 0 = all)").range(0, 1000000000);
  v.field("polish_max_shift_m", c.polish_max_shift_m,
          "polish: a result farther than this from the minimum is discarded [m]").range(0.0, 100.0);
  v.field("coarse_max_scene_surfels", c.coarse_max_scene_surfels,
          "scene surfels registered per coarse level (even stride; 0 = registration.max_scene_surfels)")
      .range(0, 1000000000);
  v.field("rank_point_stride", c.rank_point_stride,
          "rank the distinct minima by s_W on every n-th scoring point first; only those within rank_margin "
          "of the best are scored on all points (1 = all on all points)").range(1, 1000);
  v.field("rank_margin", c.rank_margin,
          "minima whose ranking s_W is within this of the best ranking s_W are scored on all points")
      .range(0.0, 1.0);
  v.section("registration", c.registration, "registration of the local map against the model (MARS)");
}

struct AcceptanceConfig {
  double gamma = 0.8;    ///< s_W must exceed this ([P] III-D "s_W above gamma")
  double tau = 100.0;    ///< both condition numbers must stay below this ([P] III-D "kappa below tau");
                         ///< tests: a box scene gives ~20-30, a few small houses among much ground
                         ///< 120-140 (RefineConfig::tracked_tau), a corridor ~1 400/inf, ground only ~6 000/inf
  SlippageConfig slippage;
};
template <class V>
void describe(V& v, AcceptanceConfig& c) {
  v.field("gamma", c.gamma, "plausibility threshold: accept only when s_W > gamma ([P] III-D)").range(0.0, 1.0);
  v.field("tau", c.tau, "slippage threshold: accept only when both kappa < tau ([P] III-D)").range(1.0, 1e12);
  v.section("slippage", c.slippage, "slippage test ([P] III-D)");
}

/// What the grid search needs of a local map W (all in the local map's frame,
/// normally the odometry frame).
struct LocalMapInput {
  const surfel::SurfelMap* surfels = nullptr;  ///< finalized surfel map of W
  std::vector<ScanRays> scans;                 ///< voxel-filtered scans with sensor origins
  Eigen::Isometry3d T_map_local_init = Eigen::Isometry3d::Identity();  ///< initial pose ([P] III-C)
  Eigen::Vector3d center_local = Eigen::Vector3d::Zero();  ///< yaw hypotheses rotate about this point
  bool search_yaw = false;  ///< resolved yaw search (no magnetometer)
  /// Initial poses beyond the grid, e.g. the pose tracked from the last
  /// accepted local map (RefineConfig::track_position); taken as they are.
  std::vector<Eigen::Isometry3d> extra_initial_poses;
  /// Ground points of W (local frame) and the least number of them on the
  /// height map: when given, every grid hypothesis gets its own initial height
  /// from the ground points placed at its horizontal offset on the model's
  /// height map ([P] III-C "initialize the height from the model's height
  /// map", per hypothesis: a GNSS error of many metres puts the ground points
  /// on roofs at the GNSS position, not at the right one).
  const std::vector<Eigen::Vector3f>* ground_points_local = nullptr;
  int min_ground_points = 50;
  /// height_map_blocks() of the height map, to share it across local maps
  /// (null: refine_local_map builds it).
  const HeightMapBlocks* height_blocks = nullptr;
};

struct Hypothesis {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< initial (dx [m], dy [m], dyaw [rad])
  Eigen::Isometry3d T_init = Eigen::Isometry3d::Identity();
  surfel::RegistrationResult registration;           ///< T_model_scene = converged T_map_local
  PlausibilityResult plausibility;                   ///< at the converged pose
  int merged = 1;                                    ///< hypotheses that converged here
  /// plausibility on all scoring points; false: on the ranking subsample only
  /// (GridSearchConfig::rank_point_stride), being no contender for the best.
  bool fully_scored = false;
};

struct RefinementResult {
  bool accepted = false;
  std::string reason;                   ///< why rejected (empty when accepted)
  Eigen::Isometry3d T_ref = Eigen::Isometry3d::Identity();  ///< best converged T_map_local
  double score = 0.0;                   ///< s_W of the best hypothesis
  double kappa_local = 0.0;             ///< local → model
  double kappa_model = 0.0;             ///< model → local
  surfel::Matrix6d information = surfel::Matrix6d::Zero();  ///< of T_ref (right perturbation, local frame)
  std::size_t n_hypotheses = 0;         ///< offsets tried
  std::size_t n_unique = 0;             ///< after merging
  double search_ms = 0.0;               ///< registration + scoring wall time
  double coarse_ms = 0.0;               ///< of which: registration on the coarse levels
  double fine_ms = 0.0;                 ///< registration on the finest level (distinct survivors)
  double score_ms = 0.0;                ///< s_W of the distinct hypotheses
  double slippage_ms = 0.0;             ///< kappa of the best
  std::vector<std::size_t> n_per_level; ///< hypotheses registered on each level (coarse → fine)
  std::vector<Hypothesis> hypotheses;   ///< unique hypotheses, best first
};

/// The offset (dx, dy, dyaw) that apply_offset turns T_init into T_target
/// (horizontal and yaw part; both frames gravity aligned, z is left to T_init).
Eigen::Vector3d offset_to(const Eigen::Isometry3d& T_init, const Eigen::Vector3d& center_local,
                          const Eigen::Isometry3d& T_target);

/// The offsets of the grid: (dx, dy, dyaw) with dx² + dy² ≤ R², dyaw only with yaw search.
std::vector<Eigen::Vector3d> grid_offsets(const GridSearchConfig& config, bool search_yaw);

/// T_hyp = shift(dx, dy) · rotation dyaw about the local map centre · T_init.
Eigen::Isometry3d apply_offset(const Eigen::Isometry3d& T_map_local_init, const Eigen::Vector3d& center_local,
                               const Eigen::Vector3d& offset);

/// Whether level `level`'s registration `r`, started at T_before, replaces
/// the previous level's pose: it ran (an iteration) and moved the pose by at
/// most max_level_shift_cells × cells[level − 1] (any move on the coarsest).
bool grid_search_level_kept(const GridSearchConfig& grid, const std::vector<double>& cells, std::size_t level,
                            const Eigen::Isometry3d& T_before, const surfel::RegistrationResult& r);

/// The registration of one grid-search level `level` of `cells` (coarse →
/// fine): coarse levels with coarse_lm, coarse_neighbourhood and
/// coarse_max_scene_surfels, the finest with registration.lm and fine_plane_ratio.
surfel::RegistrationConfig grid_search_level_config(const GridSearchConfig& grid, const std::vector<double>& cells,
                                                   std::size_t level);

/// The polish of the kept minimum T_min (GridSearchConfig::polish_plane_balance):
/// the registration of level `level` of `cells` (the finest one the minimum's
/// registration did not skip) again, with plane balancing and point-to-plane
/// weights; T_min itself when off, not converged or moved beyond polish_max_shift_m.
Eigen::Isometry3d polish_pose(const surfel::SurfelMap& model_surfels, const surfel::SurfelMap& local_surfels,
                              const Eigen::Isometry3d& T_min, const GridSearchConfig& grid,
                              const std::vector<double>& cells, std::size_t level);

/// The whole refinement of one local map. Hypotheses run in parallel (TBB).
RefinementResult refine_local_map(const surfel::SurfelMap& model_surfels, const model::HeightMap& height_map,
                                  const LocalMapInput& local, const GridSearchConfig& grid,
                                  const PlausibilityConfig& plausibility, const AcceptanceConfig& acceptance);

}  // namespace georeg::georef
