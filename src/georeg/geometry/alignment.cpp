#include "georeg/geometry/alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::geometry {
namespace {

using Points = std::span<const Eigen::Vector3d>;

std::string pair_where(std::size_t k) { return "pair " + std::to_string(k); }

/// Sizes, finiteness, weights >= 0; returns the weights (all 1 when none given).
std::vector<double> checked_weights(Points src, Points dst, std::span<const double> weights,
                                    std::size_t min_pairs, const std::string& source) {
  if (src.size() != dst.size()) {
    throw InputError(source, "dst", "expected as many target points as source points (" +
                                        std::to_string(src.size()) + "), got " +
                                        std::to_string(dst.size()));
  }
  if (!weights.empty() && weights.size() != src.size()) {
    throw InputError(source, "weights", "expected one weight per pair (" + std::to_string(src.size()) +
                                            "), got " + std::to_string(weights.size()));
  }
  std::vector<double> w(src.size(), 1.0);
  std::size_t used = 0;
  for (std::size_t k = 0; k < src.size(); ++k) {
    if (!src[k].allFinite()) throw InputError(source, pair_where(k), "expected a finite source point");
    if (!dst[k].allFinite()) throw InputError(source, pair_where(k), "expected a finite target point");
    if (!weights.empty()) {
      if (!std::isfinite(weights[k]) || weights[k] < 0.0) {
        std::ostringstream os;
        os << "expected a finite weight >= 0, got " << weights[k];
        throw InputError(source, "weight " + std::to_string(k), os.str());
      }
      w[k] = weights[k];
    }
    if (w[k] > 0.0) ++used;
  }
  if (used < min_pairs) {
    throw InputError(source, "points", "expected at least " + std::to_string(min_pairs) +
                                           " pairs with weight > 0, got " + std::to_string(used));
  }
  return w;
}

struct Moments {
  double W = 0.0;
  Eigen::Vector3d mu_src = Eigen::Vector3d::Zero(), mu_dst = Eigen::Vector3d::Zero();
  Eigen::Matrix3d C_src = Eigen::Matrix3d::Zero(), C_dst = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d Sigma = Eigen::Matrix3d::Zero();  // cross-covariance dst x src
};

Moments moments(Points src, Points dst, const std::vector<double>& w) {
  Moments m;
  for (std::size_t k = 0; k < src.size(); ++k) {
    m.W += w[k];
    m.mu_src += w[k] * src[k];
    m.mu_dst += w[k] * dst[k];
  }
  m.mu_src /= m.W;
  m.mu_dst /= m.W;
  for (std::size_t k = 0; k < src.size(); ++k) {
    const Eigen::Vector3d a = src[k] - m.mu_src, b = dst[k] - m.mu_dst;
    m.C_src += w[k] * a * a.transpose();
    m.C_dst += w[k] * b * b.transpose();
    m.Sigma += w[k] * b * a.transpose();
  }
  m.C_src /= m.W;
  m.C_dst /= m.W;
  m.Sigma /= m.W;
  return m;
}

/// Throws when a point set is coincident or collinear (3D).
void check_spread_3d(const Eigen::Matrix3d& C, const char* which, const AlignmentConfig& cfg,
                     const std::string& source) {
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues();  // ascending
  const double total = ev.sum();
  if (!(std::sqrt(std::max(total, 0.0)) >= cfg.min_spread_m)) {
    std::ostringstream os;
    os << "degenerate " << which << " points: coincident (RMS spread " << std::sqrt(std::max(total, 0.0))
       << " m < " << cfg.min_spread_m << " m); a rotation needs >= 3 non-collinear points";
    throw InputError(source, which, os.str());
  }
  if (ev[1] < cfg.degeneracy_ratio * ev[2]) {
    std::ostringstream os;
    os << "degenerate " << which << " points: collinear (principal variances " << ev[2] << ", " << ev[1]
       << " m^2); a rotation needs >= 3 non-collinear points";
    throw InputError(source, which, os.str());
  }
}

/// |dst - (s R src + t)|; horizontal only for the yaw+xy model without a z offset.
double residual(const Alignment& a, const Eigen::Vector3d& s, const Eigen::Vector3d& d, bool horizontal) {
  const Eigen::Vector3d e = d - (a.scale * (a.T_dst_src.q * s) + a.T_dst_src.t);
  return horizontal ? e.head<2>().norm() : e.norm();
}

void finish_plain(Alignment& a, Points src, Points dst, const std::vector<double>& w, bool horizontal) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < src.size(); ++k) {
    if (w[k] <= 0.0) continue;
    const double r = residual(a, src[k], dst[k], horizontal);
    sum += r * r;
    ++n;
  }
  a.rms_m = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  a.num_inliers = n;
  a.weights = w;
}

Alignment umeyama_core(Points src, Points dst, const std::vector<double>& w, const AlignmentConfig& cfg,
                       const std::string& source) {
  const Moments m = moments(src, dst, w);
  check_spread_3d(m.C_src, "src", cfg, source);
  check_spread_3d(m.C_dst, "dst", cfg, source);
  // Umeyama (1991) eq. (38)-(42): Sigma = U D V^T, R = U S V^T.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.Sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d D = svd.singularValues();  // descending
  if (D[1] < cfg.degeneracy_ratio * D[0] || !(D[0] > 0.0)) {
    throw InputError(source, "points", "degenerate correspondence: the cross-covariance has rank < 2, "
                                       "the rotation is not determined");
  }
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();
  Alignment a;
  a.scale = cfg.with_scale ? (D.asDiagonal() * S).trace() / m.C_src.trace() : 1.0;
  a.T_dst_src = SE3d(Eigen::Quaterniond(R).normalized(), m.mu_dst - a.scale * (R * m.mu_src));
  return a;
}

Alignment yaw_xy_core(Points src, Points dst, const std::vector<double>& w, const AlignmentConfig& cfg,
                      const std::string& source) {
  const Moments m = moments(src, dst, w);
  const double spread_src = m.C_src(0, 0) + m.C_src(1, 1);
  const double spread_dst = m.C_dst(0, 0) + m.C_dst(1, 1);
  for (auto [spread, which] : {std::pair{spread_src, "src"}, std::pair{spread_dst, "dst"}}) {
    if (!(std::sqrt(std::max(spread, 0.0)) >= cfg.min_spread_m)) {
      std::ostringstream os;
      os << "degenerate " << which << " points: horizontally coincident (RMS spread "
         << std::sqrt(std::max(spread, 0.0)) << " m < " << cfg.min_spread_m
         << " m); yaw needs >= 2 horizontally distinct points";
      throw InputError(source, which, os.str());
    }
  }
  // 2D Umeyama / Eggert: yaw = atan2(sum w (a x b)_z, sum w a . b) for centred a (src), b (dst).
  const double c = m.Sigma(0, 0) + m.Sigma(1, 1);
  const double s = m.Sigma(1, 0) - m.Sigma(0, 1);
  if (std::hypot(c, s) < cfg.degeneracy_ratio * std::sqrt(spread_src * spread_dst)) {
    throw InputError(source, "points", "degenerate correspondence: the yaw is not determined");
  }
  const double yaw = std::atan2(s, c);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  Alignment a;
  Eigen::Vector3d t = m.mu_dst - q * m.mu_src;
  if (!cfg.estimate_z) t.z() = 0.0;  // mu_dst.z - mu_src.z otherwise (Rz keeps z)
  a.T_dst_src = SE3d(q, t);
  return a;
}

double kernel_weight(const std::string& kernel, double x) {
  const double ax = std::abs(x);
  if (kernel == "cauchy") return 1.0 / (1.0 + x * x);
  if (kernel == "huber") return ax <= 1.0 ? 1.0 : 1.0 / ax;
  return 1.0;
}

}  // namespace

Alignment align_umeyama(Points src, Points dst, std::span<const double> weights,
                        const AlignmentConfig& config, const std::string& source) {
  const std::vector<double> w = checked_weights(src, dst, weights, 3, source);
  Alignment a = umeyama_core(src, dst, w, config, source);
  finish_plain(a, src, dst, w, false);
  return a;
}

Alignment align_yaw_xy(Points src, Points dst, std::span<const double> weights,
                       const AlignmentConfig& config, const std::string& source) {
  const std::vector<double> w = checked_weights(src, dst, weights, 2, source);
  Alignment a = yaw_xy_core(src, dst, w, config, source);
  finish_plain(a, src, dst, w, !config.estimate_z);
  return a;
}

Alignment align_robust(AlignmentModel model, Points src, Points dst, std::span<const double> weights,
                       const AlignmentConfig& config, const std::string& source) {
  const RobustAlignmentConfig& rc = config.robust;
  if (rc.kernel != "cauchy" && rc.kernel != "huber" && rc.kernel != "none") {
    throw InputError(source, InputError::field("robust.kernel"),
                     "expected cauchy, huber or none, got '" + rc.kernel + "'");
  }
  if (!(rc.scale_m > 0.0)) throw InputError(source, InputError::field("robust.scale_m"), "expected > 0");
  if (!(rc.inlier_threshold_m > 0.0)) {
    throw InputError(source, InputError::field("robust.inlier_threshold_m"), "expected > 0");
  }
  const std::size_t min_pairs = model == AlignmentModel::kSE3 ? 3 : 2;
  const bool horizontal = model == AlignmentModel::kYawXY && !config.estimate_z;
  const std::vector<double> w0 = checked_weights(src, dst, weights, min_pairs, source);
  auto fit = [&](const std::vector<double>& w) {
    return model == AlignmentModel::kSE3 ? umeyama_core(src, dst, w, config, source)
                                         : yaw_xy_core(src, dst, w, config, source);
  };

  std::vector<std::size_t> usable;
  for (std::size_t k = 0; k < src.size(); ++k)
    if (w0[k] > 0.0) usable.push_back(k);

  // 1. Consensus over minimal subsets (deterministic for a seed).
  Alignment current;
  bool have_start = false;
  if (rc.consensus_trials > 0 && usable.size() > min_pairs) {
    std::mt19937_64 rng(rc.seed);
    std::uniform_int_distribution<std::size_t> pick(0, usable.size() - 1);
    std::size_t best_count = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    const double thr2 = rc.inlier_threshold_m * rc.inlier_threshold_m;
    // A minimal subset is fitted on its own pairs, in index order: the same
    // sums as weights 1 on them and 0 elsewhere, without a pass over all pairs.
    const std::vector<double> w_subset(min_pairs, 1.0);
    std::vector<Eigen::Vector3d> src_subset(min_pairs), dst_subset(min_pairs);
    std::vector<double> best_inliers;
    for (int trial = 0; trial < rc.consensus_trials; ++trial) {
      std::vector<std::size_t> subset;
      while (subset.size() < min_pairs) {
        const std::size_t k = usable[pick(rng)];
        if (std::find(subset.begin(), subset.end(), k) == subset.end()) subset.push_back(k);
      }
      std::sort(subset.begin(), subset.end());
      for (std::size_t i = 0; i < min_pairs; ++i) {
        src_subset[i] = src[subset[i]];
        dst_subset[i] = dst[subset[i]];
      }
      Alignment h;
      try {
        h = model == AlignmentModel::kSE3 ? umeyama_core(src_subset, dst_subset, w_subset, config, source)
                                          : yaw_xy_core(src_subset, dst_subset, w_subset, config, source);
      } catch (const InputError&) {
        continue;  // degenerate minimal subset
      }
      std::size_t count = 0;
      double cost = 0.0;
      for (std::size_t k : usable) {
        const double r = residual(h, src[k], dst[k], horizontal);
        if (r * r < thr2) ++count;
        cost += std::min(r * r, thr2);
      }
      if (count > best_count || (count == best_count && cost < best_cost)) {
        best_count = count;
        best_cost = cost;
        best_inliers.assign(src.size(), 0.0);
        for (std::size_t k : usable)
          if (residual(h, src[k], dst[k], horizontal) < rc.inlier_threshold_m) best_inliers[k] = w0[k];
      }
    }
    if (best_count >= min_pairs) {
      try {
        current = fit(best_inliers);
        have_start = true;
      } catch (const InputError&) {
        have_start = false;  // inliers of the best hypothesis degenerate: fall back to all pairs
      }
    }
  }
  if (!have_start) current = fit(w0);

  // 2. IRLS with the robust kernel.
  std::vector<double> w = w0;
  int it = 0;
  for (; it < rc.max_iterations; ++it) {
    for (std::size_t k = 0; k < src.size(); ++k) {
      w[k] = w0[k] * kernel_weight(rc.kernel, residual(current, src[k], dst[k], horizontal) / rc.scale_m);
    }
    Alignment next;
    try {
      next = fit(w);
    } catch (const InputError&) {
      break;  // the weights concentrated on a degenerate set: keep the last estimate
    }
    const double d_rot = so3::log(Eigen::Quaterniond(current.T_dst_src.q.conjugate() * next.T_dst_src.q)).norm();
    const double d_trans = (next.T_dst_src.t - current.T_dst_src.t).norm();
    const double d_scale = std::abs(next.scale - current.scale);
    current = next;
    if (d_rot < rc.tolerance && d_trans < rc.tolerance && d_scale < rc.tolerance) {
      ++it;
      break;
    }
  }

  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k : usable) {
    const double r = residual(current, src[k], dst[k], horizontal);
    if (r < rc.inlier_threshold_m) {
      sum += r * r;
      ++n;
    }
  }
  current.num_inliers = n;
  current.rms_m = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  current.weights = w;
  current.iterations = it;
  return current;
}

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace georeg::geometry
