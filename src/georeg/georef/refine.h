#pragma once
// The georeferencing stage over a whole flight ([P] III-C, III-D): for every
// local map W of the odometry, initial pose from GNSS + attitude (+ height
// from the model's height map), grid search with registration against the
// model surfel map, plausibility s_W, slippage κ in both directions, and the
// accept / reject decision -> one refined_gnss.csv row (io/refined_gnss.h).
//
//   T_map_body(t_ref)   = [R_map_body | p_map_body]       initial pose      [P] III-C
//       R_map_body      = Rz(γ) · R_enu_body(attitude.csv at t_ref)   (γ: meridian convergence)
//       p_map_body      = GNSS (antenna − R_map_body · lever arm) interpolated at t_ref
//   T_map_odom,init     = yaw-only(R_map_body · R_odom_body⁻¹), p_map_body − R · p_odom_body
//   height (default)    : shift T_map_odom,init so the ground points of W lie on the
//                         model's height map (median offset)                   [P] III-C
//   grid search         : grid_search.h (hypotheses in parallel, merged, s_W, κ)
//   T_ref (map frame)   = T_map_odom,refined · T_odom_body(t_ref)
//
// Bad input never crashes and never yields a pose: a local map with no
// surfels (empty after the semantic filter), with no usable GNSS fix or
// attitude near t_ref, or lying outside the model's extent at its initial
// pose gives a rejected row with the reason and NaN pose.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "georeg/geo/converter.h"
#include "georeg/georef/grid_search.h"
#include "georeg/georef/initial_pose.h"
#include "georeg/georef/plausibility.h"
#include "georeg/io/refined_gnss.h"
#include "georeg/model/height_map.h"
#include "georeg/odometry/local_map.h"
#include "georeg/odometry/run_odometry.h"
#include "georeg/sensors/measurements.h"
#include "georeg/surfel/surfel_map.h"

namespace georeg::georef {

/// Everything `georeg refine --config FILE.yaml` reads for this stage.
struct RefineConfig {
  InitialPoseConfig initial_pose;
  GridSearchConfig grid;
  PlausibilityConfig plausibility;
  AcceptanceConfig acceptance;
  geo::GeoConfig geo;                  ///< GNSS lat/lon/h -> world CRS
  double max_attitude_gap_s = 1.0;     ///< interpolate attitude.csv only across gaps up to this [s]
  double min_points_in_model = 0.5;    ///< fraction of W's points that must fall on the model's height map
  /// Without magnetometer: once a local map is accepted, later ones start from
  /// its yaw of T_map_odom (the odometry's yaw drift is ~0.001 deg/m) and
  /// search only yaw offsets within +-tracked_yaw_range_deg instead of the
  /// full yaw range ([P] III-C searches yaw; this keeps it to the first maps).
  bool track_yaw = true;
  double tracked_yaw_range_deg = 0.0;  ///< 0 = no yaw offsets once tracked (the registration refines yaw)
  double tracked_yaw_step_deg = 5.0;
  /// Beyond [P]: once a local map is accepted, later ones get one more
  /// hypothesis, their pose through the odometry from that map's refined
  /// T_map_odom (drift ~0.03 % of the path, i.e. centimetres), besides the
  /// GNSS grid; s_W and κ decide as for every hypothesis. Where multipath
  /// exceeds the grid radius R (street canyons) it is the only start near the truth.
  bool track_position = true;
  double tracked_max_age_s = 60.0;  ///< use the tracked pose only this long after its local map [s]
  /// A best pose that agrees with the tracked one within tracked_agreement_m
  /// (at the local map's centre) needs only s_W > tracked_gamma (and both κ <
  /// tracked_tau, below): two independent registrations joined by the odometry say the same.
  /// Canyon flight: correct poses score s_W 0.75–0.82 there (facades off the
  /// model), wrong ones up to 0.73 but metres from the track.
  double tracked_gamma = 0.7;
  double tracked_agreement_m = 0.5;
  /// ... and both κ < tracked_tau instead of τ (beyond [P]). Among small
  /// houses and much open ground (the NRW tile's suburbs) correct local maps
  /// reach κ 100–350, because the ground outweighs the few walls in S; maps
  /// that really slip have κ ≥ 650. Alone they are too weak to trust (on the
  /// vegetation site, whose walls come from ALS roof outlines, maps 0.4–0.8 m
  /// off have κ 110–170), but one that agrees with the pose tracked from an
  /// accepted κ < τ map is two independent registrations saying the same.
  double tracked_tau = 200.0;
  /// The same agreement test backwards (batch runs only, beyond [P]): a
  /// local map that the rules above reject but would accept with a track
  /// (κ < tracked_tau, s_W > tracked_gamma) is accepted later when a map
  /// accepted within tracked_max_age_s after it agrees with its best pose
  /// (the first maps of a flight have no track yet).
  bool track_backward = true;
};
template <class V>
void describe(V& v, RefineConfig& c) {
  v.section("initial_pose", c.initial_pose, "initial pose of a local map from GNSS + attitude ([P] III-C)");
  v.section("grid", c.grid, "grid search over the horizontal offset (and yaw without magnetometer) ([P] III-C)");
  v.section("plausibility", c.plausibility, "plausibility score s_W on the model height map ([P] III-D)");
  v.section("acceptance", c.acceptance, "accept T_ref when s_W > gamma and both kappa < tau ([P] III-D)");
  v.section("geo", c.geo, "GNSS coordinates -> world CRS (PROJ)");
  v.field("max_attitude_gap_s", c.max_attitude_gap_s,
          "interpolate the attitude only across gaps up to this; else the local map is rejected [s]")
      .range(0.0, 3600.0);
  v.field("track_yaw", c.track_yaw,
          "without magnetometer: after the first accepted local map, start later ones from its yaw and search "
          "only +-tracked_yaw_range_deg");
  v.field("tracked_yaw_range_deg", c.tracked_yaw_range_deg,
          "yaw offsets in [-range, range) around the tracked yaw [deg] (0 = none)").range(0.0, 180.0);
  v.field("tracked_yaw_step_deg", c.tracked_yaw_step_deg, "step of the tracked yaw offsets [deg]").range(0.1, 360.0);
  v.field("track_position", c.track_position,
          "after an accepted local map, add the pose predicted from it through the odometry as one more "
          "hypothesis of later local maps (beyond [P]; helps where GNSS is off by more than R)");
  v.field("tracked_max_age_s", c.tracked_max_age_s,
          "use that prediction only while the accepted local map is at most this old [s]").range(0.0, 1e6);
  v.field("tracked_gamma", c.tracked_gamma,
          "plausibility threshold for a best pose that agrees with the tracked pose (beyond [P])").range(0.0, 1.0);
  v.field("tracked_agreement_m", c.tracked_agreement_m,
          "agreement with the tracked pose at the local map's centre for tracked_gamma / tracked_tau to apply [m]")
      .range(0.0, 1e3);
  v.field("track_backward", c.track_backward,
          "batch runs: accept an earlier rejected local map that would pass with a track (kappa < tracked_tau, "
          "s_W > tracked_gamma) when a later accepted one agrees with its best pose (beyond [P])");
  v.field("tracked_tau", c.tracked_tau,
          "slippage threshold for a best pose that agrees with the tracked pose (beyond [P]; >= acceptance.tau)")
      .range(1.0, 1e12);
  v.field("min_points_in_model", c.min_points_in_model,
          "at its initial pose at least this fraction of the local map's points must lie on filled "
          "cells of the model height map; else rejected as outside the model's extent")
      .range(0.0, 1.0);
}

/// Everything `georeg refine --config FILE.yaml` reads: the odometry that
/// makes the local maps, and this stage.
struct RefineRunConfig {
  odometry::OdometryRunConfig odometry;
  RefineConfig refine;
};
template <class V>
void describe(V& v, RefineRunConfig& c) {
  v.section("odometry", c.odometry, "odometry and local maps (as georeg odometry; local map surfel levels follow the model)");
  v.section("refine", c.refine, "georeferencing of each local map ([P] III-C, III-D)");
}

/// GNSS fixes in the model's map frame (world − origin), as body positions:
/// the antenna lever arm is removed with the attitude (the body taken as
/// level when there is no attitude within max_attitude_gap_s). No-fix rows
/// are skipped. Throws what GeoConverter throws for unusable coordinates.
std::vector<MapFix> gnss_to_map_fixes(const std::vector<sensors::GnssFix>& fixes, const geo::GeoConverter& converter,
                                      const Eigen::Vector3d& origin, const Eigen::Vector3d& lever_arm_body,
                                      const std::vector<sensors::AttitudeSample>& attitude, double max_attitude_gap_s);

/// What the stage needs besides the local maps (all map frame = world − model origin).
struct RefineInputs {
  const surfel::SurfelMap* model_surfels = nullptr;
  const model::HeightMap* height_map = nullptr;
  const HeightMapBlocks* height_blocks = nullptr;    ///< height_map_blocks(*height_map), optional (speed only)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< model map origin in the world CRS
  std::vector<MapFix> fixes;                         ///< gnss_to_map_fixes, sorted by t
  std::vector<sensors::AttitudeSample> attitude;     ///< attitude.csv (body -> ENU)
  double meridian_convergence_rad = 0.0;             ///< γ: R_map_enu = Rz(γ)
  bool has_magnetometer = true;                      ///< false: the yaw is searched too (YawSearch::kAuto)
  /// Yaw of T_map_odom of the last accepted local map (RefineConfig::track_yaw;
  /// the caller updates it from LocalMapRefinement::T_map_odom). Used only when yaw is searched.
  std::optional<double> tracked_yaw_map_odom;
  /// T_map_odom of the last accepted local map and its t_ref
  /// (RefineConfig::track_position; the caller updates it like tracked_yaw_map_odom).
  std::optional<std::pair<double, Eigen::Isometry3d>> tracked_map_odom;
};

/// One hypothesis for plotting (--debug-hypotheses).
struct HypothesisRecord {
  std::size_t local_map = 0;
  double t_ref = 0.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();   ///< dx, dy [m], dyaw [rad]
  Eigen::Vector3d p_world_init = Eigen::Vector3d::Zero();       ///< body at t_ref, initial (offset applied)
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();            ///< body at t_ref, converged
  double yaw_rad = 0.0;                               ///< converged body yaw (map frame)
  double s_W = 0.0, kappa_local = 0.0, kappa_model = 0.0;
  std::size_t s_W_points = 0;  ///< points s_W was computed on (fewer: the ranking subsample only)
  int merged = 1;                                     ///< hypotheses that converged here
  bool best = false, accepted = false;
};

struct LocalMapRefinement {
  io::RefinedGnssRow row;
  Eigen::Isometry3d T_map_body_init = Eigen::Isometry3d::Identity();  ///< initial pose (valid when searched)
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();       ///< refined odom -> map (valid when searched)
  bool yaw_tracked = false;                   ///< started from RefineInputs::tracked_yaw_map_odom
  bool position_tracked = false;              ///< had the tracked hypothesis (RefineInputs::tracked_map_odom)
  bool accepted_by_track = false;             ///< accepted with tracked_gamma (agrees with the tracked pose)
  bool initial_from_track = false;            ///< GNSS put W outside the model, or none in its window: the grid is centred on the tracked pose
  bool searched = false;                      ///< the grid search ran
  std::size_t n_unique = 0;                   ///< distinct converged hypotheses
  bool height_from_model = false;             ///< initial height from the ground points on the height map
  std::vector<HypothesisRecord> hypotheses;   ///< filled when requested
};

/// Refines one local map (odom frame). `debug`: also κ of every distinct
/// hypothesis and the records for plotting.
LocalMapRefinement refine_local_map(const odometry::LocalMap& local_map, const RefineInputs& inputs,
                                    const RefineConfig& config, bool debug = false);

/// Whether the best poses of two refinements of local maps agree: their
/// T_map_odom put the map's centre (odom frame) within `max_m` of each other.
bool poses_agree(const Eigen::Isometry3d& T_map_odom_a, const Eigen::Isometry3d& T_map_odom_b,
                 const Eigen::Vector3d& center_odom, double max_m);

/// A rejected refinement that a tracked pose could accept (RefineConfig::
/// tracked_gamma / tracked_tau): searched, both κ < tracked_tau, s_W > tracked_gamma.
bool acceptable_with_track(const LocalMapRefinement& r, const RefineConfig& config);

/// RefineConfig::track_backward over a flight's refinements in time order:
/// keeps the rejected ones a track could accept, and hands them to the next
/// accepted one that agrees with them (within tracked_max_age_s).
class BackwardTrack {
 public:
  explicit BackwardTrack(const RefineConfig& config) : config_(config) {}
  /// A rejected refinement, `row` its index in the caller's rows; kept when acceptable_with_track.
  void rejected(std::size_t row, const LocalMapRefinement& r, const Eigen::Vector3d& center_odom);
  /// An accepted refinement: the kept rows it vouches for; forgets every kept one.
  std::vector<std::size_t> accepted(const LocalMapRefinement& r);

 private:
  struct Kept {
    std::size_t row;
    double t;
    Eigen::Isometry3d T_map_odom;
    Eigen::Vector3d center_odom;
  };
  RefineConfig config_;
  std::vector<Kept> kept_;
};

/// Writes the per-hypothesis records as CSV (local_map, t_ref, dx, dy, dyaw_deg,
/// init x y, x y z, yaw_deg, s_W, kappa_local, kappa_model, merged, best, accepted).
void write_hypotheses_csv(const std::string& path, const std::vector<HypothesisRecord>& records);

}  // namespace georeg::georef
