#pragma once
// Simulated AHRS attitude (IMU + magnetometer fusion as the UAV's flight
// controller reports it, [P] III-C "a 3-axis magnetometer inside the IMU
// provides the orientation"): roll and pitch good to a few tenths of a degree,
// yaw with a few degrees of slowly varying error (Gauss–Markov). Without a
// magnetometer the yaw is not observable: attitude.csv then carries roll and
// pitch only, with yaw set to zero, and dataset.yaml says
// `attitude.has_magnetometer: false`.
#include <cstdint>
#include <string>
#include <vector>

#include "georeg/sensors/measurements.h"

namespace georeg::sim {

class TrueTrajectory;

struct AttitudeConfig {
  double rate_hz = 50.0;                ///< AHRS output rate [Hz]
  bool has_magnetometer = true;         ///< false: yaw = 0 in attitude.csv (roll/pitch only)
  double roll_pitch_sigma_deg = 0.3;    ///< σ of the slowly varying roll/pitch error [deg]
  double roll_pitch_tau_s = 30.0;       ///< correlation time of the roll/pitch error [s]
  double yaw_sigma_deg = 3.0;           ///< σ of the slowly varying yaw error [deg]
  double yaw_tau_s = 120.0;             ///< correlation time of the yaw error [s]
  double yaw_offset_deg = 0.0;          ///< constant yaw error (uncorrected declination) [deg]
  double white_noise_deg = 0.05;        ///< per-sample white noise on each angle [deg]
};

template <class V>
void describe(V& v, AttitudeConfig& c) {
  v.field("rate_hz", c.rate_hz, "AHRS attitude rate [Hz]").range(0.1, 1000.0);
  v.field("has_magnetometer", c.has_magnetometer,
          "true: full attitude with yaw error; false: roll/pitch only, yaw written as 0 "
          "(dataset.yaml attitude.has_magnetometer: false; [P] III-C yaw search)");
  v.field("roll_pitch_sigma_deg", c.roll_pitch_sigma_deg,
          "sigma of the Gauss-Markov roll/pitch error [deg] (typical AHRS 0.2-0.5)").range(0.0, 20.0);
  v.field("roll_pitch_tau_s", c.roll_pitch_tau_s, "correlation time of the roll/pitch error [s]").range(0.0, 1e5);
  v.field("yaw_sigma_deg", c.yaw_sigma_deg,
          "sigma of the Gauss-Markov yaw error [deg] (magnetometer near buildings: a few degrees)")
      .range(0.0, 90.0);
  v.field("yaw_tau_s", c.yaw_tau_s, "correlation time of the yaw error [s]").range(0.0, 1e5);
  v.field("yaw_offset_deg", c.yaw_offset_deg, "constant yaw error, e.g. uncorrected declination [deg]")
      .range(-180.0, 180.0);
  v.field("white_noise_deg", c.white_noise_deg, "white noise on each angle per sample [deg]").range(0.0, 10.0);
}

/// One AHRS output with the error that was applied (truth for analysis).
struct AttitudeSimulation {
  std::vector<sensors::AttitudeSample> samples;  ///< attitude.csv: body -> ENU
  std::vector<Eigen::Vector3d> error_rpy_rad;    ///< applied roll, pitch, yaw error per sample
};

/// Attitude samples on [t_begin, t_end] at config.rate_hz. The truth lives in
/// the map (grid) frame; the AHRS reports body -> ENU (true north), so
/// q_enu_body = Rz(−γ) · q_map_body with γ = `meridian_convergence_rad`
/// (geo::GeoConverter::meridian_convergence: yaw_grid = yaw_enu + γ; about
/// −1.5° at 7°E in UTM zone 32). The error is applied as
/// q = Rz(δψ) · Ry(δθ) · Rx(δφ) · q_true (errors in the gravity-aligned
/// frame, so δφ, δθ tilt and δψ turns the heading).
AttitudeSimulation simulate_attitude(const TrueTrajectory& truth, double t_begin, double t_end,
                                     const AttitudeConfig& config, double meridian_convergence_rad,
                                     std::uint64_t seed);

/// Yaw [rad] of a rotation body -> level frame, ZYX convention.
double yaw_of(const Eigen::Quaterniond& q);
/// The same rotation with its ZYX yaw replaced by `yaw` (roll/pitch kept).
Eigen::Quaterniond with_yaw(const Eigen::Quaterniond& q, double yaw);

}  // namespace georeg::sim
