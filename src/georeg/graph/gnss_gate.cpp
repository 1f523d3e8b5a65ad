#include "georeg/graph/gnss_gate.h"

namespace georeg::graph {

GnssGate gate_gnss(const geometry::CubicBSpline& spline, const geometry::SE3d& T_a,
                   std::span<const AbsolutePositionInput> gnss, double gate_m) {
  GnssGate g;
  g.accepted.assign(gnss.size(), true);
  if (gate_m <= 0.0) return g;
  for (std::size_t i = 0; i < gnss.size(); ++i) {
    if (!spline.contains(gnss[i].t)) continue;
    const Eigen::Vector3d predicted = T_a * spline.position(gnss[i].t);  // T_a p_X(t)
    if (!((gnss[i].p_map - predicted).norm() <= gate_m)) {
      g.accepted[i] = false;
      ++g.rejected;
    }
  }
  return g;
}

}  // namespace georeg::graph
