#include "georeg/surfel/association.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <cmath>
#include <limits>

namespace georeg::surfel {
namespace {

constexpr std::size_t kChunk = 512;  // fixed chunking → deterministic output order

struct Candidate {
  std::uint32_t model;
  double log_l;  // log N(r; 0, C) + const
  Eigen::Matrix3d W;
};

// Hard association: the candidate of highest log N(r; 0, C) = -½ (rᵀ C⁻¹ r +
// log det C) + const. rᵀ C⁻¹ r from the adjugate (C is symmetric), and C⁻¹
// (or the plane weight) only for the winner.
void associate_one_hard(std::uint32_t si, const Surfel& s, const SurfelMap& model, std::size_t level,
                        const Eigen::Isometry3d& T, const AssociationConfig& cfg, std::vector<Association>& out) {
  const Eigen::Vector3d q = T * s.mean;
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Matrix3d RSR = R * s.cov_reg * R.transpose();
  const double model_var = cfg.model_sigma_m * cfg.model_sigma_m;  // σ_model² along n_m
  const auto& ms = model.surfels(level);
  std::uint32_t nb[kMaxNeighbours];
  const std::size_t n_nb = model.neighbours(level, q, cfg.neighbourhood, nb);
  for (std::size_t k = 0; k < n_nb; ++k) __builtin_prefetch(&ms[nb[k]]);
  // The best so far by e2 + log det (lower is better); a candidate is
  // compared through log(det_b / det_c), bounded by 1 - det_c/det_b <= log <=
  // det_b/det_c - 1 so that most comparisons need no logarithm.
  bool found = false;
  double best_e2 = 0.0, best_det = 1.0;
  std::uint32_t best_mi = 0;
  Eigen::Matrix3d best_C;
  for (std::size_t k = 0; k < n_nb; ++k) {
    const std::uint32_t mi = nb[k];
    const Surfel& m = ms[mi];
    Eigen::Matrix3d C = m.cov_reg + RSR;
    if (model_var > 0.0) C.noalias() += model_var * m.normal * m.normal.transpose();
    const double a00 = C(1, 1) * C(2, 2) - C(1, 2) * C(1, 2);
    const double a01 = C(0, 2) * C(1, 2) - C(0, 1) * C(2, 2);
    const double a02 = C(0, 1) * C(1, 2) - C(0, 2) * C(1, 1);
    const double a11 = C(0, 0) * C(2, 2) - C(0, 2) * C(0, 2);
    const double a12 = C(0, 1) * C(0, 2) - C(0, 0) * C(1, 2);
    const double a22 = C(0, 0) * C(1, 1) - C(0, 1) * C(0, 1);
    const double det = C(0, 0) * a00 + C(0, 1) * a01 + C(0, 2) * a02;
    if (!(det > 0.0)) continue;
    const Eigen::Vector3d r = q - m.mean;
    const double e2 = (a00 * r.x() * r.x() + a11 * r.y() * r.y() + a22 * r.z() * r.z() +
                       2.0 * (a01 * r.x() * r.y() + a02 * r.x() * r.z() + a12 * r.y() * r.z())) /
                      det;
    bool better = !found;
    if (found) {
      const double de2 = e2 - best_e2, ratio = best_det / det;  // better iff de2 < log(ratio)
      if (de2 >= ratio - 1.0)
        better = false;
      else if (de2 < 1.0 - 1.0 / ratio)
        better = true;
      else
        better = de2 < std::log(ratio);
    }
    if (better) {
      found = true;
      best_e2 = e2;
      best_det = det;
      best_mi = mi;
      best_C = C;
    }
  }
  if (!found) return;
  const Surfel& m = ms[best_mi];
  if (cfg.plane_ratio > 0.0 && m.eigenvalues(0) <= cfg.plane_ratio * m.eigenvalues(1)) {
    const double var_n = m.normal.dot(best_C * m.normal);  // > 0: C is SPD
    out.push_back({si, best_mi, 1.0, m.normal * m.normal.transpose() / var_n});
    return;
  }
  out.push_back({si, best_mi, 1.0, best_C.inverse()});
}

void associate_one(std::uint32_t si, const Surfel& s, const SurfelMap& model, std::size_t level,
                   const Eigen::Isometry3d& T, const AssociationConfig& cfg,
                   std::vector<Candidate>& cand, std::vector<Association>& out) {
  const Eigen::Vector3d q = T * s.mean;
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Matrix3d RSR = R * s.cov_reg * R.transpose();
  const double model_var = cfg.model_sigma_m * cfg.model_sigma_m;  // σ_model² along n_m
  const auto& ms = model.surfels(level);
  cand.clear();
  std::uint32_t nb[kMaxNeighbours];
  const std::size_t n_nb = model.neighbours(level, q, cfg.neighbourhood, nb);
  for (std::size_t k = 0; k < n_nb; ++k) __builtin_prefetch(&ms[nb[k]]);
  for (std::size_t k = 0; k < n_nb; ++k) {
    const std::uint32_t mi = nb[k];
    const Surfel& m = ms[mi];
    Eigen::Matrix3d C = m.cov_reg + RSR;
    if (model_var > 0.0) C.noalias() += model_var * m.normal * m.normal.transpose();
    // Closed-form 3×3 inverse (C is SPD: both covariances are regularised).
    const double det = C.determinant();
    if (!(det > 0.0)) continue;
    const Eigen::Matrix3d W = C.inverse();
    const Eigen::Vector3d r = q - m.mean;
    const double e2 = r.dot(W * r);
    if (cfg.plane_ratio > 0.0 && m.eigenvalues(0) <= cfg.plane_ratio * m.eigenvalues(1)) {
      const double var_n = m.normal.dot(C * m.normal);  // > 0: C is SPD
      cand.push_back({mi, -0.5 * e2 - 0.5 * std::log(det), m.normal * m.normal.transpose() / var_n});
      continue;
    }
    cand.push_back({mi, -0.5 * e2 - 0.5 * std::log(det), W});
  }
  if (cand.empty()) return;
  double best = -std::numeric_limits<double>::infinity();
  std::size_t best_i = 0;
  for (std::size_t i = 0; i < cand.size(); ++i)
    if (cand[i].log_l > best) {
      best = cand[i].log_l;
      best_i = i;
    }
  if (cfg.type == AssociationType::kHard) {
    out.push_back({si, cand[best_i].model, 1.0, cand[best_i].W});
    return;
  }
  // Responsibilities, computed relative to the best component (no underflow);
  // each exp once (log_l holds the relative likelihood afterwards).
  double sum = 0.0;
  for (auto& c : cand) {
    c.log_l = std::exp(c.log_l - best);
    sum += c.log_l;
  }
  for (auto& c : cand) {
    const double w = c.log_l / sum;
    if (w >= cfg.min_responsibility) out.push_back({si, c.model, w, c.W});
  }
}

}  // namespace

std::vector<Association> associate(const std::vector<Surfel>& scene, const SurfelMap& model,
                                   std::size_t model_level, const Eigen::Isometry3d& T,
                                   const AssociationConfig& cfg) {
  const std::size_t n_chunks = (scene.size() + kChunk - 1) / kChunk;
  std::vector<std::vector<Association>> parts(n_chunks);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n_chunks, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<Candidate> cand;  // soft association only
        if (cfg.type != AssociationType::kHard) cand.reserve(27);
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
          auto& out = parts[c];
          const std::size_t end = std::min(scene.size(), (c + 1) * kChunk);
          for (std::size_t i = c * kChunk; i < end; ++i) {
            if (cfg.type == AssociationType::kHard)
              associate_one_hard(static_cast<std::uint32_t>(i), scene[i], model, model_level, T, cfg, out);
            else
              associate_one(static_cast<std::uint32_t>(i), scene[i], model, model_level, T, cfg, cand, out);
          }
        }
      },
      tbb::simple_partitioner());
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  std::vector<Association> out;
  out.reserve(total);
  for (auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace georeg::surfel
