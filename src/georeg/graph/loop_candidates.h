#pragma once
// Loop candidates between local maps and the 5 % gate ([P] III-E):
// "Additional relative pose constraints e_r with T_X(t_1) ~ T_X(t_0) T_rel stem
// from registration of time-wise or spatially neighboring local maps. [...]
// our refined GNSS poses T_ref aid in identifying spatially neighboring maps
// and initialize the relative pose T_rel for registration. We only add
// relative constraints if the initial translational distance for d_r is
// smaller than 5 % of the distance along the trajectory."
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "georeg/geometry/se3.h"
#include "georeg/graph/config.h"
#include "georeg/graph/inputs.h"

namespace georeg::graph {

/// A local map as the loop search sees it.
struct LocalMapNode {
  double t_ref = 0.0;                         ///< reference time [s]
  geometry::SE3d T_odom;                      ///< odometry pose at t_ref (T_X(t_ref) before optimisation)
  std::optional<geometry::SE3d> T_map_ref;    ///< accepted refined pose in the map frame, if any
  double path_length_m = 0.0;                 ///< odometry path length from the flight start to t_ref [m]
};

struct LoopCandidate {
  std::size_t from = 0, to = 0;   ///< node indices, from < to
  bool spatial = false;           ///< found by refined positions (else a time neighbour)
  geometry::SE3d T_init;          ///< initial T_rel = T_from^-1 T_to for the registration
};

/// Time neighbours (each node with the next config.time_neighbours ones;
/// T_init from odometry) and spatial neighbours (both refined,
/// 3D distance of the refined positions < config.spatial_radius_m, not already
/// time neighbours; T_init from the refined poses). Sorted by (from, to).
std::vector<LoopCandidate> find_loop_candidates(std::span<const LocalMapNode> nodes, const LoopConfig& config);

struct LoopGate {
  bool pass = false;
  double distance_m = 0.0;  ///< |translation of Log(T_rel^-1 T_X(t_0)^-1 T_X(t_1))|
  double limit_m = 0.0;     ///< max(fraction x path length, min_gate_m)
};

/// [P] III-E 5 % gate: the initial d_r = Log(T_rel^-1 T_current) (T_current =
/// T_X(t_0)^-1 T_X(t_1) before optimisation) must have a translational part
/// below gate_fraction x the path length between the two local maps.
LoopGate loop_gate(const geometry::SE3d& T_rel, const geometry::SE3d& T_current, double path_length_between_m,
                   const LoopConfig& config);

/// What the registration of two local maps returns (the pipeline supplies
/// surfel registration): T_rel = T_from^-1 T_to and its covariance (right perturbation).
struct LocalMapRegistration {
  geometry::SE3d T_rel;
  Matrix6d covariance = Matrix6d::Identity();
};
using RegisterLocalMaps = std::function<std::optional<LocalMapRegistration>(const LoopCandidate&)>;

struct LoopStats {
  std::size_t candidates = 0;
  std::size_t registered = 0;   ///< the callback returned a result
  std::size_t gated_out = 0;    ///< rejected by the 5 % gate
  std::size_t added = 0;
};

/// Registers every candidate with `register_maps` and returns the d_r inputs
/// that pass the gate (T_current from the nodes' odometry poses).
std::vector<RelativeInput> relative_constraints(std::span<const LocalMapNode> nodes,
                                                std::span<const LoopCandidate> candidates,
                                                const RegisterLocalMaps& register_maps, const LoopConfig& config,
                                                LoopStats* stats = nullptr);

}  // namespace georeg::graph
