#pragma once
// Anchor initialisation ([P] III-E): "Prior to optimization, we initialize
// yaw and horizontal 2D position of the GNSS anchor pose T_a by aligning the
// refined GNSS positions with the corresponding spline positions" (Eggert /
// Umeyama restricted to yaw + xy, geometry/alignment.h). The vertical offset
// is the (weighted) mean height difference. Fallback: raw GNSS positions when
// fewer than two local maps were refined.
#include <cstddef>
#include <span>
#include <string>

#include "georeg/geometry/b_spline.h"
#include "georeg/geometry/se3.h"
#include "georeg/graph/config.h"
#include "georeg/graph/inputs.h"

namespace georeg::graph {

enum class AnchorSource { kRefined, kRawGnss, kSingleFix, kNone };
const char* anchor_source_name(AnchorSource s);

struct AnchorInit {
  geometry::SE3d T_a;                  ///< odom -> map: Rz(yaw), (x, y, z)
  AnchorSource source = AnchorSource::kNone;
  std::size_t pairs = 0;               ///< positions aligned
  std::size_t inliers = 0;             ///< of which inliers (robust alignment)
  double rms_m = 0.0;                  ///< RMS residual over the inliers [m]
};

/// Aligns spline positions p_X(t) (odom) with refined positions (map), or with
/// raw GNSS when fewer than 2 refined poses lie inside the spline. With one
/// absolute position only: the yaw of `fallback` (identity if none) and the
/// translation that maps that one position. Without any: `fallback` (source kNone).
/// Entries outside the spline's time range are ignored.
AnchorInit initialize_anchor(const geometry::CubicBSpline& spline, std::span<const AbsolutePoseInput> refined,
                             std::span<const AbsolutePositionInput> gnss, const GraphConfig& config,
                             const geometry::SE3d& fallback = geometry::SE3d());

}  // namespace georeg::graph
