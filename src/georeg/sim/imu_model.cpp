#include "georeg/sim/imu_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "georeg/sim/gauss_markov.h"
#include "georeg/sim/trajectory_generator.h"

namespace georeg::sim {

sensors::ImuSample ideal_imu(const TrueTrajectory& truth, double t, double gravity) {
  const TrueState s = truth.state(t);
  const Eigen::Vector3d g_map(0.0, 0.0, -gravity);
  sensors::ImuSample m;
  m.t = t;
  m.gyro = s.omega_body;
  m.accel = s.q_map_body.conjugate() * (s.a_map - g_map);  // f = Rᵀ(a − g)
  return m;
}

namespace {
bool clip(Eigen::Vector3d& v, double limit) {
  if (limit <= 0.0) return false;
  bool clipped = false;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i]) > limit) {
      v[i] = std::copysign(limit, v[i]);
      clipped = true;
    }
  }
  return clipped;
}
}  // namespace

ImuSimulation simulate_imu(const TrueTrajectory& truth, double t_begin, double t_end,
                           const ImuConfig& c, std::uint64_t seed) {
  if (!(c.rate_hz > 0.0)) throw std::invalid_argument("simulate_imu: rate_hz must be > 0");
  if (!(t_end >= t_begin)) throw std::invalid_argument("simulate_imu: t_end < t_begin");
  const double dt = 1.0 / c.rate_hz;
  const auto n = static_cast<std::size_t>(std::floor((t_end - t_begin) * c.rate_hz + 1e-9)) + 1;
  Rng rng(stream_seed(seed, "imu"));

  ImuSimulation out;
  out.samples.reserve(n);
  out.bias.reserve(n);
  // Discrete-time equivalents of the continuous densities (Kalibr's IMU noise model).
  const double sigma_g = c.gyro_noise_density * std::sqrt(c.rate_hz);
  const double sigma_a = c.accel_noise_density * std::sqrt(c.rate_hz);
  const double sigma_bg = c.gyro_bias_random_walk * std::sqrt(dt);
  const double sigma_ba = c.accel_bias_random_walk * std::sqrt(dt);

  ImuBias b;
  if (c.noise) {
    b.gyro = rng.normal3(c.gyro_bias_initial_sigma);
    b.accel = rng.normal3(c.accel_bias_initial_sigma);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double t = t_begin + static_cast<double>(k) * dt;
    sensors::ImuSample m = ideal_imu(truth, std::min(t, truth.t_end()), c.gravity);
    m.t = t;
    b.t = t;
    if (c.noise) {
      m.gyro += b.gyro + rng.normal3(sigma_g);
      m.accel += b.accel + rng.normal3(sigma_a);
    }
    const bool sat_g = clip(m.gyro, c.gyro_saturation);
    const bool sat_a = clip(m.accel, c.accel_saturation);
    if (sat_g || sat_a) ++out.saturated;
    out.samples.push_back(m);
    out.bias.push_back(b);
    if (c.noise) {
      b.gyro += rng.normal3(sigma_bg);
      b.accel += rng.normal3(sigma_ba);
    }
  }
  return out;
}

}  // namespace georeg::sim
