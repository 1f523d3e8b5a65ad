#pragma once
// Robust kernels ρ(s) of the squared Mahalanobis distance s = e² (Ceres
// convention): the cost of one factor is ½ ρ(s), its IRLS weight ρ'(s).
//   none   ρ = s
//   huber  ρ = s (s ≤ k²),  2k√s − k² (else)
//   cauchy ρ = k² log(1 + s/k²)
//   tukey  ρ = k²/3 (1 − (1 − s/k²)³) (s ≤ k²),  k²/3 (else)
// k = RobustKernelConfig::scale, in units of the Mahalanobis distance
// (dimensionless: residuals are whitened by the surfel covariances).
#include <array>
#include <utility>

namespace georeg::surfel {

enum class RobustKernelType { kNone, kHuber, kCauchy, kTukey };

constexpr auto enum_entries(RobustKernelType) {
  return std::array{std::pair{RobustKernelType::kNone, "none"},
                    std::pair{RobustKernelType::kHuber, "huber"},
                    std::pair{RobustKernelType::kCauchy, "cauchy"},
                    std::pair{RobustKernelType::kTukey, "tukey"}};
}

struct RobustKernelConfig {
  RobustKernelType type = RobustKernelType::kCauchy;
  double scale = 3.0;
};

template <class V>
void describe(V& v, RobustKernelConfig& c) {
  v.field("type", c.type,
          "robust kernel of the Mahalanobis distance: none, huber, cauchy, tukey (default cauchy: "
          "keeps a gradient for far matches, downweights clutter not in the model)");
  v.field("scale", c.scale, "kernel scale k in Mahalanobis-distance units").range(1e-6, 1e6);
}

/// ρ(s) for s = e² ≥ 0.
double robust_rho(const RobustKernelConfig& k, double s);
/// ρ'(s) (IRLS weight) for s = e² ≥ 0.
double robust_weight(const RobustKernelConfig& k, double s);

}  // namespace georeg::surfel
