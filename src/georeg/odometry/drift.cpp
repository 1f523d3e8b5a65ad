#include "georeg/odometry/drift.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "georeg/common/error.h"
#include "georeg/geometry/alignment.h"

namespace georeg::odometry {
namespace {

Eigen::Isometry3d iso(const sensors::StampedPose& p, const Eigen::Vector3d& offset) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.q.normalized().toRotationMatrix();
  T.translation() = p.p - offset;
  return T;
}

}  // namespace

DriftResult evaluate_drift(const sensors::Trajectory& est, const sensors::Trajectory& truth,
                           const DriftConfig& cfg) {
  DriftResult r;
  // Match by stamp.
  std::vector<Eigen::Isometry3d> E, G;
  if (!truth.empty()) {
    const Eigen::Vector3d offset = truth.front().p;  // world CRS → small numbers
    for (const auto& e : est) {
      auto it = std::lower_bound(truth.begin(), truth.end(), e.t,
                                 [](const sensors::StampedPose& p, double t) { return p.t < t; });
      const sensors::StampedPose* best = nullptr;
      if (it != truth.end()) best = &*it;
      if (it != truth.begin() && (!best || std::abs((it - 1)->t - e.t) < std::abs(best->t - e.t))) best = &*(it - 1);
      if (best && std::abs(best->t - e.t) <= cfg.stamp_tolerance_s) {
        E.push_back(iso(e, Eigen::Vector3d::Zero()));
        G.push_back(iso(*best, offset));
      } else {
        ++r.unmatched;
      }
    }
  } else {
    r.unmatched = est.size();
  }
  r.matched = E.size();
  if (r.matched < 3)
    throw InputError("drift", "", "need at least 3 estimated poses with a truth pose at their stamp, got " +
                                      std::to_string(r.matched));

  // Truth path length (cumulative, per matched pose).
  std::vector<double> s(G.size(), 0.0);
  for (std::size_t i = 1; i < G.size(); ++i) s[i] = s[i - 1] + (G[i].translation() - G[i - 1].translation()).norm();
  r.path_length_m = s.back();

  // ATE after a rigid alignment of the whole trajectory.
  std::vector<Eigen::Vector3d> src, dst;
  for (std::size_t i = 0; i < E.size(); ++i) {
    src.push_back(E[i].translation());
    dst.push_back(G[i].translation());
  }
  // A straight flight leaves the rotation about its line free: then the body
  // axes (1 m along x, y, z of every pose) join the positions to fix it.
  geometry::Alignment a;
  try {
    a = geometry::align_umeyama(src, dst, {}, {}, "drift: trajectory alignment");
  } catch (const InputError&) {
    std::vector<Eigen::Vector3d> s2 = src, d2 = dst;
    for (std::size_t i = 0; i < E.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        s2.push_back(E[i] * Eigen::Vector3d::Unit(k));
        d2.push_back(G[i] * Eigen::Vector3d::Unit(k));
      }
    a = geometry::align_umeyama(s2, d2, {}, {}, "drift: trajectory alignment (positions + body axes)");
  }
  double sum2 = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const double e = (a.T_dst_src * src[i] - dst[i]).norm();
    sum2 += e * e;
    r.ate_max_m = std::max(r.ate_max_m, e);
  }
  r.ate_rmse_m = std::sqrt(sum2 / static_cast<double>(src.size()));
  if (r.path_length_m > 0.0) {
    r.ate_rmse_pct = 100.0 * r.ate_rmse_m / r.path_length_m;
    r.ate_max_pct = 100.0 * r.ate_max_m / r.path_length_m;
  }

  // RPE over segments of truth path length L.
  double tsum = 0.0, rsum = 0.0;
  for (double L : cfg.segment_lengths_m) {
    SegmentDrift sd;
    sd.length_m = L;
    double ts = 0.0, rs = 0.0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < G.size(); i += std::max<std::size_t>(cfg.start_step, 1)) {
      j = std::max(j, i);
      while (j < G.size() && s[j] - s[i] < L) ++j;
      if (j >= G.size()) break;
      const Eigen::Isometry3d dG = G[i].inverse() * G[j];
      const Eigen::Isometry3d dE = E[i].inverse() * E[j];
      const Eigen::Isometry3d err = dG.inverse() * dE;
      ts += err.translation().norm() / L;
      rs += Eigen::AngleAxisd(err.linear()).angle() * 180.0 / M_PI / L;
      ++sd.count;
    }
    if (sd.count > 0) {
      sd.translation_pct = 100.0 * ts / static_cast<double>(sd.count);
      sd.rotation_deg_per_m = rs / static_cast<double>(sd.count);
    }
    tsum += 100.0 * ts;
    rsum += rs;
    r.segments += sd.count;
    r.per_length.push_back(sd);
  }
  if (r.segments > 0) {
    r.rpe_translation_pct = tsum / static_cast<double>(r.segments);
    r.rpe_rotation_deg_per_m = rsum / static_cast<double>(r.segments);
  }
  return r;
}

}  // namespace georeg::odometry
