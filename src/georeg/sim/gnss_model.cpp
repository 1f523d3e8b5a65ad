#include "georeg/sim/gnss_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/sim/gauss_markov.h"
#include "georeg/sim/trajectory_generator.h"

namespace georeg::sim {

void check_consistency(const GnssConfig& c, const std::string& source) {
  if (!(c.multipath_onset_fraction < c.multipath_full_fraction))
    throw InputError(source, InputError::field("gnss.multipath_onset_fraction"),
                     "expected multipath_onset_fraction < multipath_full_fraction, got " +
                         std::to_string(c.multipath_onset_fraction) + " >= " +
                         std::to_string(c.multipath_full_fraction));
  if (!(c.outlier_min_m <= c.outlier_max_m))
    throw InputError(source, InputError::field("gnss.outlier_min_m"),
                     "expected outlier_min_m <= outlier_max_m, got " + std::to_string(c.outlier_min_m) +
                         " > " + std::to_string(c.outlier_max_m));
  if (c.outlier_share + c.dropout_share >= 1.0)
    throw InputError(source, InputError::field("gnss.outlier_share"),
                     "expected outlier_share + dropout_share < 1");
}

double multipath_target(double f, const GnssConfig& c) {
  const double span = c.multipath_full_fraction - c.multipath_onset_fraction;
  if (span <= 0.0) return f >= c.multipath_full_fraction ? c.multipath_max_m : 0.0;
  const double x = std::clamp((f - c.multipath_onset_fraction) / span, 0.0, 1.0);
  return c.multipath_max_m * x * x * (3.0 - 2.0 * x);
}

namespace {

/// Two-state Markov chain with stationary share `share` of "on" and mean
/// on-duration `burst_s` (exponential sojourns, discretised per epoch).
class BurstProcess {
 public:
  BurstProcess(double share, double burst_s, double dt, Rng& rng) {
    if (share <= 0.0) return;
    p_exit_ = std::min(1.0, dt / burst_s);
    p_enter_ = std::min(1.0, p_exit_ * share / (1.0 - share));
    on_ = rng.bernoulli(share);
  }
  /// Advances one epoch; returns true if a new burst started.
  bool step(Rng& rng) {
    if (p_exit_ == 0.0) return false;
    if (on_) {
      if (rng.bernoulli(p_exit_)) on_ = false;
      return false;
    }
    if (rng.bernoulli(p_enter_)) {
      on_ = true;
      return true;
    }
    return false;
  }
  bool on() const { return on_; }

 private:
  double p_enter_ = 0.0, p_exit_ = 0.0;
  bool on_ = false;
};

Eigen::Vector3d draw_outlier(const GnssConfig& c, Rng& rng) {
  const double mag = rng.uniform(c.outlier_min_m, c.outlier_max_m);
  const double az = rng.uniform(0.0, 2.0 * std::numbers::pi);
  return {mag * std::cos(az), mag * std::sin(az), 0.25 * mag * rng.uniform(-1.0, 1.0)};
}

}  // namespace

std::vector<GnssEpoch> simulate_gnss(const TrueTrajectory& truth, double t_begin, double t_end,
                                     const GnssConfig& c, const SkyQuery& sky, std::uint64_t seed) {
  if (!(c.rate_hz > 0.0)) throw std::invalid_argument("simulate_gnss: rate_hz must be > 0");
  const double dt = 1.0 / c.rate_hz;
  const auto n = static_cast<std::size_t>(std::floor((t_end - t_begin) * c.rate_hz + 1e-9)) + 1;
  Rng rng(stream_seed(seed, "gnss"));

  GaussMarkov bias_x(c.bias_horizontal_sigma_m, c.bias_tau_s, rng);
  GaussMarkov bias_y(c.bias_horizontal_sigma_m, c.bias_tau_s, rng);
  GaussMarkov bias_z(c.bias_vertical_sigma_m, c.bias_tau_s, rng);
  GaussMarkov mp_factor(c.multipath_variation, c.multipath_variation_tau_s, rng);
  GaussMarkov mp_angle(0.6, c.multipath_variation_tau_s, rng);     // wander of the direction [rad]
  GaussMarkov mp_up(1.0, c.multipath_variation_tau_s, rng);        // sign/size of the vertical part
  BurstProcess outlier(c.outlier_share, c.outlier_burst_s, dt, rng);
  // Random drop-outs share the epochs that are not outliers.
  const double dropout_share = c.outlier_share < 1.0 ? c.dropout_share / (1.0 - c.outlier_share) : 0.0;
  BurstProcess dropout(std::min(dropout_share, 0.99), c.dropout_burst_s, dt, rng);
  Eigen::Vector3d outlier_offset = draw_outlier(c, rng);
  Eigen::Vector3d mp = Eigen::Vector3d::Zero();
  double mp_magnitude = 0.0, mp_vertical = 0.0;      // low-passed horizontal size [m], vertical part [m]
  Eigen::Vector2d mp_direction = Eigen::Vector2d::UnitX();  // low-passed horizontal direction (unit)
  const double alpha = c.multipath_tau_s > 0.0 ? 1.0 - std::exp(-dt / c.multipath_tau_s) : 1.0;
  const double sigma_model_h2 = c.bias_horizontal_sigma_m * c.bias_horizontal_sigma_m +
                                c.noise_horizontal_m * c.noise_horizontal_m;

  std::vector<GnssEpoch> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    GnssEpoch e;
    e.t = t_begin + static_cast<double>(k) * dt;
    const TrueState s = truth.state(std::min(e.t, truth.t_end()));
    e.antenna_map = s.p_map + s.q_map_body * c.lever_arm_m;
    if (k > 0) {
      bias_x.step(dt, rng);
      bias_y.step(dt, rng);
      bias_z.step(dt, rng);
      mp_factor.step(dt, rng);
      mp_angle.step(dt, rng);
      mp_up.step(dt, rng);
      if (outlier.step(rng)) outlier_offset = draw_outlier(c, rng);
      dropout.step(rng);
    }
    e.bias = {bias_x.value(), bias_y.value(), bias_z.value()};

    // Multipath: the offset follows a target set by the blocked sky, pointing
    // away from the blocking side (mirror images of facades), with a slowly
    // wandering direction and magnitude.
    const SkyView view = sky ? sky(e.antenna_map) : SkyView{};
    e.blocked_fraction = view.blocked_fraction;
    // The random factor varies the size below the configured maximum, never
    // beyond it: multipath_max_m is the largest offset of the flight ([P] III-C).
    const double target = std::min(c.multipath_max_m, multipath_target(view.blocked_fraction, c) *
                                                          std::max(0.0, 1.0 + mp_factor.value()));
    Eigen::Vector2d away = -view.blocked_direction;
    const double one_sided = std::min(1.0, away.norm());
    const double base_angle = one_sided > 1e-6 ? std::atan2(away.y(), away.x()) : 0.0;
    // Symmetric blocking (canyon): the direction is mostly the random wander.
    const double angle = base_angle + mp_angle.value() / std::max(0.25, one_sided);
    // Magnitude and direction follow their targets separately: low-passing the
    // offset vector itself would let a wandering direction cancel the offset,
    // i.e. make multipath smallest in the most symmetric (deepest) canyons.
    // The receiver ran before the first epoch: it starts settled on its target.
    const double a = k == 0 ? 1.0 : alpha;
    mp_magnitude += a * (target - mp_magnitude);
    const Eigen::Vector2d dir_target(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d dir_next = mp_direction + a * (dir_target - mp_direction);
    if (dir_next.norm() > 1e-9) mp_direction = dir_next.normalized();
    mp_vertical += a * (c.multipath_vertical_ratio * target * std::tanh(mp_up.value()) - mp_vertical);
    mp = Eigen::Vector3d(mp_magnitude * mp_direction.x(), mp_magnitude * mp_direction.y(), mp_vertical);
    e.multipath = mp;

    e.noise = {rng.normal(c.noise_horizontal_m), rng.normal(c.noise_horizontal_m),
               rng.normal(c.noise_vertical_m)};
    e.is_outlier = outlier.on();
    if (e.is_outlier) e.outlier = outlier_offset + rng.normal3(0.02 * outlier_offset.norm());
    e.has_fix = !(dropout.on() && !e.is_outlier) && view.blocked_fraction <= c.dropout_blocked_fraction;

    // Reported σ: what the receiver believes, a fraction of what the model
    // has (it does see the degraded sky via its DOP, never the outliers).
    const double target_h = multipath_target(view.blocked_fraction, c);
    const double sigma_h = std::sqrt(sigma_model_h2 + 0.5 * target_h * target_h);
    e.reported_sigma_h = std::max(c.reported_sigma_min_m, c.reported_sigma_ratio * sigma_h);
    e.reported_sigma_v = c.reported_vertical_ratio * e.reported_sigma_h;
    out.push_back(e);
  }
  return out;
}

}  // namespace georeg::sim
