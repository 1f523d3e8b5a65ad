#include "georeg/eval/trajectory_error.h"

#include <algorithm>
#include <cmath>

namespace georeg::eval {

std::optional<Eigen::Vector3d> position_at(const sensors::Trajectory& truth, double t, double max_gap_s) {
  if (truth.empty() || !std::isfinite(t) || t < truth.front().t || t > truth.back().t) return std::nullopt;
  const auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                   [](const sensors::StampedPose& s, double x) { return s.t < x; });
  if (it->t == t) return it->p;
  const auto& a = *(it - 1);  // it != begin: t > front().t here
  const auto& b = *it;
  if (b.t - a.t > max_gap_s) return std::nullopt;
  const double s = (t - a.t) / (b.t - a.t);
  return Eigen::Vector3d(a.p + s * (b.p - a.p));
}

std::vector<ErrorSample> position_errors(const sensors::Trajectory& estimate, const sensors::Trajectory& truth,
                                         double max_gap_s) {
  std::vector<ErrorSample> out;
  out.reserve(estimate.size());
  for (const auto& e : estimate) {
    const auto p = position_at(truth, e.t, max_gap_s);
    if (p) out.push_back({e.t, e.p - *p});
  }
  return out;
}

PositionError summarize(const std::vector<ErrorSample>& errors, std::size_t unmatched) {
  PositionError r;
  r.unmatched = unmatched;
  if (errors.empty()) return r;
  double s3 = 0.0, s2 = 0.0, mx = 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& e : errors) {
    sum += e.error;
    s3 += e.error.squaredNorm();
    s2 += e.error.head<2>().squaredNorm();
    mx = std::max(mx, e.error.norm());
  }
  r.n = errors.size();
  r.rmse_m = std::sqrt(s3 / double(r.n));
  r.rmse_2d_m = std::sqrt(s2 / double(r.n));
  r.max_m = mx;
  r.mean_m = sum / double(r.n);
  return r;
}

PositionError position_error(const sensors::Trajectory& estimate, const sensors::Trajectory& truth, double max_gap_s) {
  const auto errors = position_errors(estimate, truth, max_gap_s);
  return summarize(errors, estimate.size() - errors.size());
}

}  // namespace georeg::eval
