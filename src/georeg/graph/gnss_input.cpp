#include "georeg/graph/gnss_input.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <optional>
#include <string>

namespace georeg::graph {
namespace {

/// Attitude at t: slerp between the neighbouring samples (sorted by t) when at
/// most max_gap_s apart, the nearest sample within max_gap_s at the ends.
std::optional<Eigen::Quaterniond> attitude_at(const std::vector<sensors::AttitudeSample>& att, double t,
                                              double max_gap_s) {
  if (att.empty()) return std::nullopt;
  const auto it = std::lower_bound(att.begin(), att.end(), t, [](const auto& a, double x) { return a.t < x; });
  if (it == att.begin())
    return it->t - t <= max_gap_s ? std::optional(it->q_enu_body.normalized()) : std::nullopt;
  if (it == att.end())
    return t - att.back().t <= max_gap_s ? std::optional(att.back().q_enu_body.normalized()) : std::nullopt;
  const auto& a = *(it - 1);
  const auto& b = *it;
  if (b.t - a.t > max_gap_s) return std::nullopt;
  return a.q_enu_body.normalized().slerp((t - a.t) / (b.t - a.t), b.q_enu_body.normalized());
}

}  // namespace

std::vector<AbsolutePositionInput> gnss_to_map(const io::Dataset& ds, const GnssInputConfig& config,
                                               GnssInputStats* stats) {
  GnssInputStats st;
  st.no_fix = ds.gnss_dropped_no_fix;
  std::vector<AbsolutePositionInput> out;
  if (ds.gnss.empty()) {
    if (stats) *stats = st;
    return out;
  }
  const geo::GeoConverter conv(ds.info.crs, config.geo);
  const Eigen::Vector3d lever = ds.info.gnss.lever_arm_m;
  const bool has_lever = lever.squaredNorm() > 0.0;
  out.reserve(ds.gnss.size());
  for (const sensors::GnssFix& f : ds.gnss) {
    if (f.status == sensors::GnssStatus::kNoFix) {
      ++st.no_fix;
      continue;
    }
    ++st.fixes;
    const Eigen::Vector3d p_antenna = conv.to_world(f.lat_deg, f.lon_deg, f.alt_m) - ds.info.origin;
    // R_map_enu = Rz(gamma): ENU yaw -> grid yaw (geo/converter.h).
    const Eigen::Matrix3d R_map_enu =
        Eigen::AngleAxisd(conv.meridian_convergence(f.lat_deg, f.lon_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    AbsolutePositionInput g;
    g.t = f.t;
    g.p_map = p_antenna;
    if (has_lever) {
      const auto q = attitude_at(ds.attitude, f.t, config.max_attitude_gap_s);
      Eigen::Matrix3d R_map_body = R_map_enu;  // level body, yaw irrelevant for a vertical lever arm
      if (q)
        R_map_body = R_map_enu * q->toRotationMatrix();
      else
        ++st.level_lever_arm;
      g.p_map -= R_map_body * lever;
    }
    g.covariance = R_map_enu * f.cov_m2.asDiagonal() * R_map_enu.transpose();
    out.push_back(g);
  }
  if (st.level_lever_arm > 0)
    st.warnings.push_back(std::to_string(st.level_lever_arm) + " of " + std::to_string(st.fixes) +
                          " GNSS fixes have no attitude within " + std::to_string(config.max_attitude_gap_s) +
                          " s: their lever arm was removed with the body taken as level");
  if (stats) *stats = st;
  return out;
}

}  // namespace georeg::graph
