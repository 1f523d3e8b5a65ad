#include "georeg/graph/anchor_init.h"

#include <vector>

#include "georeg/common/error.h"
#include "georeg/geometry/alignment.h"

namespace georeg::graph {

const char* anchor_source_name(AnchorSource s) {
  switch (s) {
    case AnchorSource::kRefined: return "refined";
    case AnchorSource::kRawGnss: return "raw_gnss";
    case AnchorSource::kSingleFix: return "single_fix";
    case AnchorSource::kNone: return "none";
  }
  return "?";
}

AnchorInit initialize_anchor(const geometry::CubicBSpline& spline, std::span<const AbsolutePoseInput> refined,
                             std::span<const AbsolutePositionInput> gnss, const GraphConfig& config,
                             const geometry::SE3d& fallback) {
  std::vector<Eigen::Vector3d> src, dst;
  AnchorSource source = AnchorSource::kRefined;
  for (const AbsolutePoseInput& r : refined) {
    if (!spline.contains(r.t)) continue;
    src.push_back(spline.position(r.t));
    dst.push_back(r.T_map_body.t);
  }
  if (src.size() < 2) {
    src.clear();
    dst.clear();
    source = AnchorSource::kRawGnss;
    for (const AbsolutePositionInput& g : gnss) {
      if (!spline.contains(g.t)) continue;
      src.push_back(spline.position(g.t));
      dst.push_back(g.p_map);
    }
  }
  AnchorInit out;
  out.pairs = src.size();
  if (src.empty()) {
    out.T_a = fallback;
    out.source = AnchorSource::kNone;
    return out;
  }
  auto single_fix = [&] {
    // One position (or all at one place): keep the fallback's yaw (gravity
    // aligned) and move it onto the mean fix.
    const double yaw = geometry::yaw_of(fallback.q);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < src.size(); ++i) d += dst[i] - q * src[i];
    out.T_a = geometry::SE3d(q, d / static_cast<double>(src.size()));
    out.source = AnchorSource::kSingleFix;
    out.inliers = src.size();
    return out;
  };
  if (src.size() == 1) return single_fix();
  geometry::AlignmentConfig ac = config.anchor_alignment;
  ac.estimate_z = true;
  geometry::Alignment a;
  try {
    // [P] III-E: Eggert / Umeyama alignment restricted to yaw + 2D position.
    a = config.robust_anchor_init
            ? geometry::align_robust(geometry::AlignmentModel::kYawXY, src, dst, {}, ac, "anchor initialisation")
            : geometry::align_yaw_xy(src, dst, {}, ac, "anchor initialisation");
  } catch (const InputError&) {
    return single_fix();  // degenerate geometry (e.g. hovering): yaw is unobservable
  }
  out.T_a = a.T_dst_src;
  out.source = source;
  out.inliers = a.num_inliers;
  out.rms_m = a.rms_m;
  return out;
}

}  // namespace georeg::graph
