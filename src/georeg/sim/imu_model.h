#pragma once
// Simulated strap-down IMU: gyroscope and accelerometer from the true
// trajectory's derivatives, with white noise, bias random walk and saturation
// (DESIGN.md §7; the noise model is the continuous-time one of Kalibr / Basalt,
// the one [P] III-E's preintegration e_Δ assumes).
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "georeg/sensors/measurements.h"

namespace georeg::sim {

class TrueTrajectory;

/// Defaults: a typical MEMS unit. White-noise densities from the InvenSense
/// ICM-20948 datasheet (the IMU inside an Ouster OS-0: gyro 0.015 °/s/√Hz,
/// accel 230 µg/√Hz); bias random walks of the order Kalibr's EuRoC ADIS16448
/// calibration gives (gyro 1.9e-5 rad/s²/√Hz, accel 3e-3 m/s³/√Hz, here the
/// accelerometer 10× quieter since the ICM is a consumer part with a
/// temperature-stable board); turn-on biases of ±0.3 °/s and ±50 mg class.
struct ImuConfig {
  double rate_hz = 200.0;
  bool noise = true;                        ///< false: perfect measurements (tests)
  double gyro_noise_density = 2.6e-4;       ///< σ_g [rad/s/√Hz]
  double accel_noise_density = 2.3e-3;      ///< σ_a [m/s²/√Hz]
  double gyro_bias_random_walk = 1.9e-5;    ///< σ_bg [rad/s²/√Hz]
  double accel_bias_random_walk = 3.0e-4;   ///< σ_ba [m/s³/√Hz]
  double gyro_bias_initial_sigma = 5.0e-3;  ///< σ of the turn-on gyro bias per axis [rad/s]
  double accel_bias_initial_sigma = 0.05;   ///< σ of the turn-on accel bias per axis [m/s²]
  double gravity = 9.80665;                 ///< |g| [m/s²] (standard gravity; map z is up)
  double gyro_saturation = 34.9;            ///< |ω| clip per axis [rad/s] (2000 °/s); 0 = off
  double accel_saturation = 156.9;          ///< |f| clip per axis [m/s²] (16 g); 0 = off
};

template <class V>
void describe(V& v, ImuConfig& c) {
  v.field("rate_hz", c.rate_hz, "IMU sample rate [Hz]").range(1.0, 10000.0);
  v.field("noise", c.noise, "add white noise and bias random walk (false: perfect IMU)");
  v.field("gyro_noise_density", c.gyro_noise_density,
          "gyro white noise density [rad/s/sqrt(Hz)] (ICM-20948: 0.015 deg/s/sqrt(Hz))").range(0.0, 1.0);
  v.field("accel_noise_density", c.accel_noise_density,
          "accelerometer white noise density [m/s^2/sqrt(Hz)] (ICM-20948: 230 ug/sqrt(Hz))").range(0.0, 10.0);
  v.field("gyro_bias_random_walk", c.gyro_bias_random_walk,
          "gyro bias random walk [rad/s^2/sqrt(Hz)] (Kalibr EuRoC ADIS16448: 1.9e-5)").range(0.0, 1.0);
  v.field("accel_bias_random_walk", c.accel_bias_random_walk,
          "accelerometer bias random walk [m/s^3/sqrt(Hz)]").range(0.0, 10.0);
  v.field("gyro_bias_initial_sigma", c.gyro_bias_initial_sigma,
          "sigma of the turn-on gyro bias per axis [rad/s]").range(0.0, 1.0);
  v.field("accel_bias_initial_sigma", c.accel_bias_initial_sigma,
          "sigma of the turn-on accelerometer bias per axis [m/s^2]").range(0.0, 10.0);
  v.field("gravity", c.gravity, "magnitude of gravity [m/s^2] (9.80665 standard; or local)").range(9.7, 9.9);
  v.field("gyro_saturation", c.gyro_saturation, "gyro range per axis [rad/s]; 0 = unlimited").range(0.0, 1000.0);
  v.field("accel_saturation", c.accel_saturation, "accelerometer range per axis [m/s^2]; 0 = unlimited").range(0.0, 10000.0);
}

/// The true biases at one IMU sample (for truth/imu_bias.csv and tests).
struct ImuBias {
  double t = 0.0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< ω_b [rad/s]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< α_b [m/s²]
};

struct ImuSimulation {
  std::vector<sensors::ImuSample> samples;  ///< what the IMU reports (imu.csv)
  std::vector<ImuBias> bias;                ///< the true bias of each sample
  std::size_t saturated = 0;                ///< samples with at least one clipped axis
};

/// Ideal measurement of the body frame at the true state: angular velocity in
/// body and specific force f = Rᵀ(a − g) with g = (0, 0, −gravity) in the map
/// frame (gravity-aligned, z up).
sensors::ImuSample ideal_imu(const TrueTrajectory& truth, double t, double gravity);

/// IMU samples on [t_begin, t_end] at config.rate_hz (first sample at t_begin):
/// m = ideal + bias + white noise (σ_d = density·√rate), the bias then walks
/// by σ_rw·√dt per step ([P] III-E's bias model). Deterministic for a seed.
ImuSimulation simulate_imu(const TrueTrajectory& truth, double t_begin, double t_end,
                           const ImuConfig& config, std::uint64_t seed);

}  // namespace georeg::sim
