#include "georeg/sim/attitude_model.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "georeg/common/units.h"
#include "georeg/sim/gauss_markov.h"
#include "georeg/sim/trajectory_generator.h"

namespace georeg::sim {

namespace {
Eigen::Quaterniond rz(double a) { return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); }
}  // namespace

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

Eigen::Quaterniond with_yaw(const Eigen::Quaterniond& q, double yaw) {
  return (rz(yaw - yaw_of(q)) * q).normalized();
}

AttitudeSimulation simulate_attitude(const TrueTrajectory& truth, double t_begin, double t_end,
                                     const AttitudeConfig& c, double meridian_convergence_rad,
                                     std::uint64_t seed) {
  if (!(c.rate_hz > 0.0)) throw std::invalid_argument("simulate_attitude: rate_hz must be > 0");
  const double dt = 1.0 / c.rate_hz;
  const auto n = static_cast<std::size_t>(std::floor((t_end - t_begin) * c.rate_hz + 1e-9)) + 1;
  Rng rng(stream_seed(seed, "attitude"));
  GaussMarkov roll(c.roll_pitch_sigma_deg * kRadPerDeg, c.roll_pitch_tau_s, rng);
  GaussMarkov pitch(c.roll_pitch_sigma_deg * kRadPerDeg, c.roll_pitch_tau_s, rng);
  GaussMarkov yaw(c.yaw_sigma_deg * kRadPerDeg, c.yaw_tau_s, rng);
  const Eigen::Quaterniond q_enu_map = rz(-meridian_convergence_rad);  // R_enu_grid
  const double white = c.white_noise_deg * kRadPerDeg;

  AttitudeSimulation out;
  out.samples.reserve(n);
  out.error_rpy_rad.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = t_begin + static_cast<double>(k) * dt;
    if (k > 0) {
      roll.step(dt, rng);
      pitch.step(dt, rng);
      yaw.step(dt, rng);
    }
    const Eigen::Vector3d e(roll.value() + rng.normal(white), pitch.value() + rng.normal(white),
                            c.yaw_offset_deg * kRadPerDeg + yaw.value() + rng.normal(white));
    const Eigen::Quaterniond q_true = q_enu_map * truth.state(std::min(t, truth.t_end())).q_map_body;
    Eigen::Quaterniond q = rz(e.z()) * Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitX()) * q_true;
    q.normalize();
    if (!c.has_magnetometer) q = with_yaw(q, 0.0);
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    out.samples.push_back({t, q});
    out.error_rpy_rad.push_back(e);
  }
  return out;
}

}  // namespace georeg::sim
