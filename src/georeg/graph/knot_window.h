#pragma once
// Which knots of T_X a residual touches ([P] III-E: "N knots being active per
// scan"), and how two windows share knots: Ceres forbids a parameter block
// twice in one residual, so a residual between times t_a <= t_b uses the
// sorted union of knots i_a..i_a+3 and i_b..i_b+3 (4 to 8 blocks) and each
// window refers to it through slots.
#include <array>
#include <cstddef>
#include <vector>

#include "georeg/geometry/b_spline.h"

namespace georeg::graph {

/// One time on the spline: active knots first_knot..first_knot+3 and u in [0, 1].
struct KnotWindow {
  std::size_t first_knot = 0;
  double u = 0.0;
};

/// The knots of a residual at two times.
struct KnotPair {
  std::vector<std::size_t> knots;  ///< sorted unique knot indices (4..8)
  std::array<int, 4> slots_a{};    ///< index into knots of window a's j-th knot
  std::array<int, 4> slots_b{};
  KnotWindow a, b;
};

/// Window of time t on a spline (t must satisfy spline.contains(t)).
inline KnotWindow knot_window(const geometry::CubicBSpline& spline, double t) {
  const geometry::SplineSegment s = spline.segment(t);
  return {s.first_knot, s.u};
}

/// Union of two windows (a, b in any order).
inline KnotPair knot_pair(const KnotWindow& a, const KnotWindow& b) {
  KnotPair p;
  p.a = a;
  p.b = b;
  const std::size_t lo = a.first_knot < b.first_knot ? a.first_knot : b.first_knot;
  const std::size_t hi = a.first_knot < b.first_knot ? b.first_knot : a.first_knot;
  if (hi - lo <= 3) {
    for (std::size_t k = lo; k <= hi + 3; ++k) p.knots.push_back(k);
  } else {
    for (std::size_t k = 0; k < 4; ++k) p.knots.push_back(lo + k);
    for (std::size_t k = 0; k < 4; ++k) p.knots.push_back(hi + k);
  }
  auto slot_of = [&](std::size_t knot) {
    for (std::size_t i = 0; i < p.knots.size(); ++i)
      if (p.knots[i] == knot) return static_cast<int>(i);
    return -1;  // unreachable: every window knot is in the union
  };
  for (int j = 0; j < 4; ++j) {
    p.slots_a[j] = slot_of(a.first_knot + j);
    p.slots_b[j] = slot_of(b.first_knot + j);
  }
  return p;
}

}  // namespace georeg::graph
