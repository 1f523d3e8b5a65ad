#pragma once
// Gate of raw GNSS fixes against the odometry prediction (beyond [P]): gross
// outliers (hundreds of metres, e.g. [P] 14-18-47) would otherwise drag the
// trajectory even through a Huber loss. A fix is rejected when it lies
// farther than gate_m from T_a p_X(t), with T_a from the robust (consensus)
// anchor initialisation, or after a solve from the optimised trajectory.
#include <cstddef>
#include <span>
#include <vector>

#include "georeg/geometry/b_spline.h"
#include "georeg/geometry/se3.h"
#include "georeg/graph/inputs.h"

namespace georeg::graph {

struct GnssGate {
  std::vector<bool> accepted;  ///< per fix (fixes outside the spline's time range count as accepted;
                               ///< the problem builder skips them as "outside")
  std::size_t rejected = 0;
};

/// gate_m <= 0 accepts every fix.
GnssGate gate_gnss(const geometry::CubicBSpline& spline, const geometry::SE3d& T_a,
                   std::span<const AbsolutePositionInput> gnss, double gate_m);

}  // namespace georeg::graph
