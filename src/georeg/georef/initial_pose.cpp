#include "georeg/georef/initial_pose.h"

#include <algorithm>
#include <cmath>

namespace georeg::georef {

std::optional<Eigen::Vector3d> interpolate_fix(const std::vector<MapFix>& fixes, double t,
                                               const InitialPoseConfig& cfg, std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<Eigen::Vector3d> {
    if (why) *why = w;
    return std::nullopt;
  };
  if (fixes.empty()) return fail("no GNSS fix at all");
  auto it = std::lower_bound(fixes.begin(), fixes.end(), t, [](const MapFix& f, double x) { return f.t < x; });
  if (it != fixes.end() && it != fixes.begin()) {
    const MapFix& b = *it;
    const MapFix& a = *(it - 1);
    if (b.t - a.t <= cfg.max_fix_gap_s && b.t > a.t) {
      const double s = (t - a.t) / (b.t - a.t);
      return Eigen::Vector3d((1.0 - s) * a.p + s * b.p);
    }
  }
  // Nearest fix within the extrapolation limit (drop-out around t).
  double best = 1e300;
  const MapFix* nearest = nullptr;
  for (auto c : {it, it == fixes.begin() ? it : it - 1}) {
    if (c == fixes.end()) continue;
    if (std::abs(c->t - t) < best) {
      best = std::abs(c->t - t);
      nearest = &*c;
    }
  }
  if (nearest && best <= cfg.max_extrapolation_s) return nearest->p;
  return fail("no GNSS fix within " + std::to_string(cfg.max_extrapolation_s) + " s of t = " +
              std::to_string(t) + " s (GNSS drop-out)");
}

std::optional<Eigen::Quaterniond> interpolate_attitude(const std::vector<sensors::AttitudeSample>& att,
                                                       double t, double max_gap_s) {
  if (att.empty()) return std::nullopt;
  auto it = std::lower_bound(att.begin(), att.end(), t,
                             [](const sensors::AttitudeSample& a, double x) { return a.t < x; });
  if (it == att.begin()) {
    return it->t - t <= max_gap_s ? std::optional(it->q_enu_body.normalized()) : std::nullopt;
  }
  if (it == att.end()) {
    const auto& last = att.back();
    return t - last.t <= max_gap_s ? std::optional(last.q_enu_body.normalized()) : std::nullopt;
  }
  const auto& a = *(it - 1);
  const auto& b = *it;
  if (b.t - a.t > max_gap_s) return std::nullopt;
  const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  return a.q_enu_body.normalized().slerp(s, b.q_enu_body.normalized());
}

std::optional<double> ground_height_offset(const model::HeightMap& map,
                                           const std::vector<Eigen::Vector3d>& ground, int min_points) {
  std::vector<double> d;
  d.reserve(ground.size());
  for (const auto& p : ground) {
    const float h = map.height_at(p.x(), p.y());
    if (!std::isnan(h) && p.allFinite()) d.push_back(double(h) - p.z());
  }
  if (static_cast<int>(d.size()) < min_points) return std::nullopt;
  auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

Eigen::Matrix3d rot_z(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace georeg::georef
