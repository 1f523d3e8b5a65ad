#include "georeg/graph/loop_candidates.h"

#include <algorithm>
#include <cmath>

namespace georeg::graph {

std::vector<LoopCandidate> find_loop_candidates(std::span<const LocalMapNode> nodes, const LoopConfig& config) {
  std::vector<LoopCandidate> out;
  const std::size_t n = nodes.size();
  const std::size_t k_time = static_cast<std::size_t>(std::max(config.time_neighbours, 0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool time_neighbour = j - i <= k_time;
      if (time_neighbour) {
        out.push_back({i, j, false, nodes[i].T_odom.inverse() * nodes[j].T_odom});
        continue;
      }
      if (!nodes[i].T_map_ref || !nodes[j].T_map_ref) continue;
      const double d = (nodes[i].T_map_ref->t - nodes[j].T_map_ref->t).norm();
      if (d < config.spatial_radius_m)
        out.push_back({i, j, true, nodes[i].T_map_ref->inverse() * *nodes[j].T_map_ref});
    }
  }
  return out;
}

LoopGate loop_gate(const geometry::SE3d& T_rel, const geometry::SE3d& T_current, double path_length_between_m,
                   const LoopConfig& config) {
  LoopGate g;
  // [P] III-E: translational part of the initial d_r = Log(T_rel^-1 T_X(t_0)^-1 T_X(t_1)).
  g.distance_m = geometry::se3::log(geometry::SE3d(T_rel.inverse() * T_current)).head<3>().norm();
  g.limit_m = std::max(config.gate_fraction * std::abs(path_length_between_m), config.min_gate_m);
  g.pass = std::isfinite(g.distance_m) && g.distance_m < g.limit_m;
  return g;
}

std::vector<RelativeInput> relative_constraints(std::span<const LocalMapNode> nodes,
                                                std::span<const LoopCandidate> candidates,
                                                const RegisterLocalMaps& register_maps, const LoopConfig& config,
                                                LoopStats* stats) {
  LoopStats s;
  std::vector<RelativeInput> out;
  for (const LoopCandidate& c : candidates) {
    ++s.candidates;
    if (c.from >= nodes.size() || c.to >= nodes.size()) continue;
    const std::optional<LocalMapRegistration> r = register_maps(c);
    if (!r) continue;
    ++s.registered;
    const LocalMapNode& a = nodes[c.from];
    const LocalMapNode& b = nodes[c.to];
    const LoopGate g = loop_gate(r->T_rel, a.T_odom.inverse() * b.T_odom, b.path_length_m - a.path_length_m, config);
    if (!g.pass) {
      ++s.gated_out;
      continue;
    }
    out.push_back({a.t_ref, b.t_ref, r->T_rel, r->covariance});
    ++s.added;
  }
  if (stats) *stats = s;
  return out;
}

}  // namespace georeg::graph
