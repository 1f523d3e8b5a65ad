#pragma once
// Point-set alignment: find T (and optionally a scale s) with
//   dst_k ~= s R src_k + t
// for corresponding points, in closed form (Umeyama 1991; Eggert et al. 1997
// compare the closed forms), restricted to yaw + horizontal translation for
// the GNSS anchor T_a ([P] III-E: "initialize yaw and horizontal 2D position
// of the GNSS anchor pose by aligning the refined GNSS positions with the
// corresponding spline positions"), and a robust variant for outliers.
//
// Robust variant (align_robust): a deterministic consensus stage followed by
// iteratively reweighted least squares (IRLS).
//  1. Consensus (if consensus_trials > 0): minimal subsets (3 pairs for SE(3),
//     2 for yaw+xy) are drawn with a seeded std::mt19937_64; each hypothesis
//     is scored by the number of pairs with residual < inlier_threshold_m
//     (ties: smaller sum of truncated squared residuals); the best one, refit
//     on its inliers, starts the IRLS. This keeps the IRLS out of the basin
//     of gross outliers (GNSS outliers of hundreds of metres).
//  2. IRLS: weights w_k = w0_k * kernel(r_k / scale_m) (Huber or Cauchy),
//     closed-form weighted refit, until the transform changes by less than
//     tolerance or max_iterations.
// Pairs whose final residual is below inlier_threshold_m count as inliers.
// Residuals are 3D, except for the yaw+xy model with estimate_z = false: then
// they are horizontal, so an unknown height offset (e.g. ellipsoidal vs
// normal heights) does not turn every pair into an outlier.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "georeg/geometry/se3.h"

namespace georeg::geometry {

struct RobustAlignmentConfig {
  std::string kernel = "cauchy";    ///< "cauchy", "huber" or "none"
  double scale_m = 1.0;             ///< kernel scale c [m]
  int max_iterations = 50;          ///< IRLS iterations
  double tolerance = 1e-10;         ///< stop when rotation [rad] and translation [m] change less
  int consensus_trials = 200;       ///< minimal-subset hypotheses (0: start from the plain fit)
  double inlier_threshold_m = 3.0;  ///< residual below which a pair is an inlier [m]
  std::uint64_t seed = 1;           ///< seed of the subset sampler
};
template <class V>
void describe(V& v, RobustAlignmentConfig& c) {
  v.field("kernel", c.kernel, "robust kernel of the IRLS: cauchy, huber or none");
  v.field("scale_m", c.scale_m, "kernel scale c [m]");
  v.field("max_iterations", c.max_iterations, "IRLS iterations");
  v.field("tolerance", c.tolerance, "stop when the update is below this (rotation [rad], translation [m])");
  v.field("consensus_trials", c.consensus_trials,
          "minimal-subset hypotheses before the IRLS (0: start from the plain least-squares fit)");
  v.field("inlier_threshold_m", c.inlier_threshold_m, "residual below which a pair is an inlier [m]");
  v.field("seed", c.seed, "seed of the minimal-subset sampler (deterministic)");
}

struct AlignmentConfig {
  bool with_scale = false;          ///< also estimate a scale s (SE(3) model only)
  bool estimate_z = true;           ///< yaw+xy model: also estimate the z offset (weighted mean)
  double degeneracy_ratio = 1e-9;   ///< collinear if 2nd/1st principal variance below this
  double min_spread_m = 1e-6;       ///< coincident if the RMS spread is below this [m]
  RobustAlignmentConfig robust;
};
template <class V>
void describe(V& v, AlignmentConfig& c) {
  v.field("with_scale", c.with_scale, "estimate a scale too (similarity; SE(3) model only)");
  v.field("estimate_z", c.estimate_z,
          "yaw+xy model: estimate the vertical offset as the weighted mean z difference");
  v.field("degeneracy_ratio", c.degeneracy_ratio,
          "points count as collinear when the 2nd/1st principal variance is below this");
  v.field("min_spread_m", c.min_spread_m, "points count as coincident when their RMS spread is below this [m]");
  v.section("robust", c.robust, "robust (consensus + IRLS) alignment");
}

/// Result: dst ~= scale * (T_dst_src.q * src) + T_dst_src.t.
struct Alignment {
  SE3d T_dst_src;
  double scale = 1.0;
  double rms_m = 0.0;                ///< RMS residual over inliers (all pairs with weight > 0 for plain fits)
  std::size_t num_inliers = 0;       ///< plain fits: number of pairs
  std::vector<double> weights;       ///< final per-pair weights (robust fit), else the input weights
  int iterations = 0;                ///< IRLS iterations (0 for plain fits)
};

/// Model of align_robust.
enum class AlignmentModel { kSE3, kYawXY };

/// Umeyama: full SE(3) (or Sim(3) with config.with_scale), least squares with
/// optional per-pair weights (empty = all 1; must be finite and >= 0).
/// Needs >= 3 pairs, not collinear, not coincident; throws georeg::InputError
/// (source `source`) otherwise or when sizes differ / values are not finite.
Alignment align_umeyama(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst,
                        std::span<const double> weights = {}, const AlignmentConfig& config = {},
                        const std::string& source = "umeyama alignment");

/// Yaw + horizontal translation (+ z offset when config.estimate_z, else
/// t.z = 0): R = Rz(yaw), least squares with optional weights. Needs >= 2
/// pairs whose horizontal positions are not coincident.
Alignment align_yaw_xy(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst,
                       std::span<const double> weights = {}, const AlignmentConfig& config = {},
                       const std::string& source = "yaw-xy alignment");

/// Robust alignment (consensus + IRLS, see the top of this file).
Alignment align_robust(AlignmentModel model, std::span<const Eigen::Vector3d> src,
                       std::span<const Eigen::Vector3d> dst, std::span<const double> weights = {},
                       const AlignmentConfig& config = {},
                       const std::string& source = "robust alignment");

/// Yaw angle [rad] of a rotation (rotation about z of its heading), atan2(R10, R00).
double yaw_of(const Eigen::Quaterniond& q);

}  // namespace georeg::geometry
