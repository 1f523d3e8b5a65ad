#pragma once
// Simulated GNSS receiver near buildings (DESIGN.md §7, [P] III-C and Table I):
// position = true antenna position + slowly varying bias (Gauss–Markov)
//          + multipath offset growing with the blocked part of the sky
//            (up to the 16 m [P] saw in canyons), pointing away from the
//            blocking facades, temporally correlated
//          + white noise (vertical noisier than horizontal)
//          + bursts of gross outliers (hundreds of metres, [P] 14-18-47)
// with drop-outs (no fix) and an optimistic reported covariance (a fraction of
// the true error, as real receivers report). Errors are computed in the map
// frame (metres); the simulator converts positions to lat/lon/ellipsoidal
// height with the geo module.
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "georeg/sensors/measurements.h"

namespace georeg::sim {

class TrueTrajectory;

struct GnssConfig {
  double rate_hz = 5.0;                                        ///< fix rate [Hz]
  Eigen::Vector3d lever_arm_m = Eigen::Vector3d(0.0, 0.0, 0.25);  ///< antenna in body [m]
  // white noise
  double noise_horizontal_m = 0.3;   ///< σ per horizontal axis [m]
  double noise_vertical_m = 0.6;     ///< σ vertical [m]
  // slowly varying bias (atmosphere, orbits, clocks)
  double bias_horizontal_sigma_m = 1.0;  ///< stationary σ per horizontal axis [m]
  double bias_vertical_sigma_m = 2.0;    ///< stationary σ vertical [m]
  double bias_tau_s = 300.0;             ///< correlation time [s]
  // multipath / NLOS where the sky is blocked
  double multipath_max_m = 16.0;           ///< offset at (and beyond) full blocking, never exceeded [m] ([P] III-C: 16 m)
  double multipath_onset_fraction = 0.15;  ///< blocked sky fraction below which there is none
  double multipath_full_fraction = 0.6;    ///< blocked sky fraction giving multipath_max_m
  double multipath_tau_s = 8.0;            ///< time constant with which the offset follows the sky [s]
  double multipath_variation = 0.3;        ///< relative σ of the random magnitude factor
  double multipath_variation_tau_s = 20.0; ///< correlation time of that factor and of the direction wander [s]
  double multipath_vertical_ratio = 0.5;   ///< vertical offset as a fraction of the horizontal one
  // gross outliers
  double outlier_share = 0.0;        ///< long-run fraction of fixes that are gross outliers
  double outlier_burst_s = 5.0;      ///< mean length of an outlier burst [s]
  double outlier_min_m = 100.0;      ///< smallest outlier offset [m]
  double outlier_max_m = 800.0;      ///< largest outlier offset [m]
  // drop-outs
  double dropout_share = 0.01;             ///< long-run fraction of epochs without fix (random bursts)
  double dropout_burst_s = 2.0;            ///< mean length of a drop-out [s]
  double dropout_blocked_fraction = 0.85;  ///< no fix at all where more of the sky is blocked
  bool write_no_fix_rows = true;           ///< drop-outs as status -1 rows with NaN (else: no row)
  // what the receiver reports
  double reported_sigma_ratio = 0.3;  ///< reported σ / the σ the model actually has (optimistic < 1)
  double reported_sigma_min_m = 0.3;  ///< floor of the reported horizontal σ [m]
  double reported_vertical_ratio = 1.5;  ///< reported vertical σ / horizontal σ
  // sky query
  int sky_rays = 96;                   ///< rays per sky-blocking query (upper hemisphere)
  double sky_elevation_mask_deg = 10.0;  ///< satellites below this elevation are ignored [deg]
};

template <class V>
void describe(V& v, GnssConfig& c) {
  v.field("rate_hz", c.rate_hz, "fix rate [Hz]").range(0.1, 100.0);
  v.field("lever_arm_m", c.lever_arm_m, "antenna phase centre in the body frame [x, y, z] [m]").range(-10.0, 10.0);
  v.field("noise_horizontal_m", c.noise_horizontal_m, "white noise sigma per horizontal axis [m]").range(0.0, 100.0);
  v.field("noise_vertical_m", c.noise_vertical_m, "white noise sigma vertical [m]").range(0.0, 100.0);
  v.field("bias_horizontal_sigma_m", c.bias_horizontal_sigma_m,
          "Gauss-Markov bias: stationary sigma per horizontal axis [m]").range(0.0, 100.0);
  v.field("bias_vertical_sigma_m", c.bias_vertical_sigma_m, "Gauss-Markov bias: stationary sigma vertical [m]")
      .range(0.0, 100.0);
  v.field("bias_tau_s", c.bias_tau_s, "Gauss-Markov bias: correlation time [s]").range(0.0, 1e6);
  v.field("multipath_max_m", c.multipath_max_m,
          "multipath offset at full sky blocking and the largest horizontal offset of the flight (the random "
          "variation stays below it) [m] ([P] III-C saw up to 16 m)").range(0.0, 1000.0);
  v.field("multipath_onset_fraction", c.multipath_onset_fraction,
          "blocked sky fraction below which there is no multipath").range(0.0, 1.0);
  v.field("multipath_full_fraction", c.multipath_full_fraction,
          "blocked sky fraction that gives multipath_max_m").range(0.0, 1.0);
  v.field("multipath_tau_s", c.multipath_tau_s, "time constant with which the offset follows the sky [s]")
      .range(0.0, 1e4);
  v.field("multipath_variation", c.multipath_variation, "relative sigma of the random magnitude factor")
      .range(0.0, 1.0);
  v.field("multipath_variation_tau_s", c.multipath_variation_tau_s,
          "correlation time of the magnitude factor and direction wander [s]").range(0.0, 1e4);
  v.field("multipath_vertical_ratio", c.multipath_vertical_ratio,
          "vertical multipath offset as a fraction of the horizontal one").range(0.0, 10.0);
  v.field("outlier_share", c.outlier_share, "long-run fraction of fixes that are gross outliers").range(0.0, 0.99);
  v.field("outlier_burst_s", c.outlier_burst_s, "mean length of an outlier burst [s]").range(0.01, 1e5);
  v.field("outlier_min_m", c.outlier_min_m, "smallest gross outlier offset [m]").range(0.0, 1e6);
  v.field("outlier_max_m", c.outlier_max_m, "largest gross outlier offset [m]").range(0.0, 1e6);
  v.field("dropout_share", c.dropout_share, "long-run fraction of epochs without fix (random bursts)")
      .range(0.0, 0.99);
  v.field("dropout_burst_s", c.dropout_burst_s, "mean length of a drop-out [s]").range(0.01, 1e5);
  v.field("dropout_blocked_fraction", c.dropout_blocked_fraction,
          "no fix at all where a larger fraction of the sky is blocked").range(0.0, 1.0);
  v.field("write_no_fix_rows", c.write_no_fix_rows,
          "write drop-outs as status -1 rows with NaN position (false: leave the rows out)");
  v.field("reported_sigma_ratio", c.reported_sigma_ratio,
          "reported sigma / actual model sigma (< 1: optimistic like real receivers)").range(0.0, 10.0);
  v.field("reported_sigma_min_m", c.reported_sigma_min_m, "floor of the reported horizontal sigma [m]")
      .range(0.0, 100.0);
  v.field("reported_vertical_ratio", c.reported_vertical_ratio, "reported vertical sigma / horizontal sigma")
      .range(0.0, 100.0);
  v.field("sky_rays", c.sky_rays, "rays per sky-blocking query at the antenna").range(8, 4096);
  v.field("sky_elevation_mask_deg", c.sky_elevation_mask_deg, "elevation mask of the sky query [deg]")
      .range(0.0, 80.0);
}

/// Throws georeg::InputError(source, field, ...) for inconsistent values
/// (e.g. onset >= full fraction, outlier_min_m > outlier_max_m).
void check_consistency(const GnssConfig& c, const std::string& source);

/// What the true world blocks of the sky at a point.
struct SkyView {
  double blocked_fraction = 0.0;  ///< share of sky rays above the mask that hit something
  /// Mean horizontal unit vector towards the blocked rays (map frame); its
  /// length in [0, 1] says how one-sided the blocking is (0: none or symmetric).
  Eigen::Vector2d blocked_direction = Eigen::Vector2d::Zero();
};
using SkyQuery = std::function<SkyView(const Eigen::Vector3d& p_map)>;

/// One GNSS epoch with its full truth (truth/gnss_truth.csv).
struct GnssEpoch {
  double t = 0.0;
  Eigen::Vector3d antenna_map = Eigen::Vector3d::Zero();  ///< true antenna position [m]
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();         ///< Gauss–Markov part [m]
  Eigen::Vector3d multipath = Eigen::Vector3d::Zero();    ///< multipath part [m]
  Eigen::Vector3d noise = Eigen::Vector3d::Zero();        ///< white part [m]
  Eigen::Vector3d outlier = Eigen::Vector3d::Zero();      ///< gross outlier part [m] (0 if none)
  double blocked_fraction = 0.0;
  bool is_outlier = false;
  bool has_fix = true;                      ///< false: drop-out (status -1)
  double reported_sigma_h = 0.0;            ///< reported σ per horizontal axis [m]
  double reported_sigma_v = 0.0;            ///< reported vertical σ [m]

  Eigen::Vector3d error() const { return bias + multipath + noise + outlier; }
  Eigen::Vector3d measured_map() const { return antenna_map + error(); }
};

/// Multipath magnitude target [m] for a blocked sky fraction f (linear ramp
/// from onset to full fraction, smoothstep-shaped, capped at multipath_max_m).
double multipath_target(double blocked_fraction, const GnssConfig& c);

/// GNSS epochs on [t_begin, t_end] at config.rate_hz. `sky` is queried at
/// every epoch's true antenna position (map frame). Deterministic for a seed.
std::vector<GnssEpoch> simulate_gnss(const TrueTrajectory& truth, double t_begin, double t_end,
                                     const GnssConfig& config, const SkyQuery& sky,
                                     std::uint64_t seed);

}  // namespace georeg::sim
