#pragma once
// Covariance of the odometry constraint T_o ([P] III-E d_o) from the
// registration's information matrix H (surfel/result.h: right perturbation
// T ← T·Exp(δ), δ = [ρ; φ], scene = body frame at the scan stamp).
//
// T_o = T_odom_kf⁻¹ T_odom_body; with the keyframe map held fixed, a right
// perturbation of T_odom_body is the same right perturbation of T_o, so H
// is also T_o's information in d_o's tangent space ([P]:
// d_o = Log(T_o⁻¹ T_X(t_k)⁻¹ T_X(t_s)) is a right-perturbation residual).
//
// Scaling (documented choice): the whitened surfel residuals are neither
// independent nor exactly Gaussian (neighbouring points share surfels, the
// keyframe map itself is uncertain), so H⁻¹ is far too optimistic.
//   Σ = scale · H⁺ + diag(σ_t,min² I, σ_r,min² I) + Σ_unobs
// where H⁺ is the pseudo-inverse on H's observable directions, Σ_unobs puts
// σ_t,unobs² / σ_r,unobs² on every direction H does not constrain (eigenvalue
// ≤ observable_ratio · λ_max, e.g. along a corridor), and the floors keep a
// single constraint from dominating the pose graph.
#include "georeg/surfel/types.h"

namespace georeg::odometry {

// Calibration (session 12, keyframes every 5 m): against the simulator's truth the
// d_o errors of 1 659 scans per flight are 1–3 mm / 0.005° per axis. Σ with
// scale 100 and floors 5 mm / 0.02° was 3–8× too wide in σ (whitened error RMS
// 0.12–0.32 on campus, canyon, NRW campus), loose enough that the IMU and the
// raw GNSS bent the trajectory after the last accepted local map: NRW campus
// with refined poses only up to 100 s, RMSE 0.079 m, 0.09 m off the odometry's
// shape after 60 s. Σ / 4 (scale 25, floors 2.5 mm / 0.01°; whitened RMS then
// 0.24–0.65, still a margin for real sensors' calibration and timing errors)
// gives 0.065 m there and lower or equal RMSE on all 9 Table I flights
// (session 13, with the raw GNSS covariance inflation of graph/config.h:
// optimised with raw GNSS campus 1.785 → 1.744 m, with refined outliers
// 0.103 → 0.095 m; docs/results.md). Without that inflation the tighter d_o
// made the campus raw-GNSS solve creep for 21 LM iterations; with it, 3.
struct CovarianceConfig {
  double scale = 25.0;                       ///< multiplies H⁻¹
  double min_sigma_translation_m = 0.0025;   ///< additive floor per translation axis [m]
  double min_sigma_rotation_deg = 0.01;      ///< additive floor per rotation axis [deg]
  double unobserved_sigma_translation_m = 1.0;  ///< along translation directions H does not see [m]
  double unobserved_sigma_rotation_deg = 5.0;   ///< about rotation directions H does not see [deg]
  double observable_ratio = 1e-6;            ///< eigenvalues of H below this · λ_max count as unobserved
};
template <class V>
void describe(V& v, CovarianceConfig& c) {
  v.field("scale", c.scale,
          "odometry constraint covariance = scale * H^-1 + floors: H (registration information) assumes "
          "independent surfel residuals, which overstates the certainty").range(1e-6, 1e12);
  v.field("min_sigma_translation_m", c.min_sigma_translation_m, "additive sigma floor per translation axis [m]")
      .range(0.0, 100.0);
  v.field("min_sigma_rotation_deg", c.min_sigma_rotation_deg, "additive sigma floor per rotation axis [deg]")
      .range(0.0, 180.0);
  v.field("unobserved_sigma_translation_m", c.unobserved_sigma_translation_m,
          "sigma along translation directions the registration does not constrain [m]").range(0.0, 1e6);
  v.field("unobserved_sigma_rotation_deg", c.unobserved_sigma_rotation_deg,
          "sigma about rotation directions the registration does not constrain [deg]").range(0.0, 1e6);
  v.field("observable_ratio", c.observable_ratio,
          "eigenvalues of H below this fraction of the largest count as unobserved").range(0.0, 1.0);
}

/// Σ of T_o (6×6, [ρ; φ], right perturbation) from the registration information H.
/// H = 0 (no registration) gives the unobserved sigmas on every axis.
surfel::Matrix6d relative_pose_covariance(const surfel::Matrix6d& H, const CovarianceConfig& config);

}  // namespace georeg::odometry
