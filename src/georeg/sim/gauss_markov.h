#pragma once
// Seeded noise for the flight sensors: one independent random stream per
// sensor (so changing the GNSS settings does not change the IMU noise), a
// portable standard normal (the same numbers with libstdc++ and libc++), and
// the first-order Gauss–Markov process used for slowly varying errors
// (GNSS bias, multipath wander, AHRS yaw error).
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

namespace georeg::sim {

/// Seed of the stream `tag` derived from the scenario seed (FNV-1a of the tag
/// mixed with the seed by splitmix64).
inline std::uint64_t stream_seed(std::uint64_t seed, std::string_view tag) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : tag) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (h | 1ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// A random stream: uniform and standard-normal draws (Marsaglia polar method;
/// std::normal_distribution is not specified bit-exactly across libraries).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }
  double normal(double sigma) { return sigma * normal(); }
  Eigen::Vector3d normal3(double sigma) {
    const double x = normal(sigma), y = normal(sigma), z = normal(sigma);
    return {x, y, z};
  }
  /// True with probability p.
  bool bernoulli(double p) { return uniform() < p; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// First-order Gauss–Markov process x' = −x/τ + w with stationary standard
/// deviation σ, sampled exactly: x_{k+1} = φ x_k + σ √(1−φ²) n, φ = e^{−Δt/τ}.
/// Starts from its stationary distribution.
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double sigma, double tau_s, Rng& rng) : sigma_(sigma), tau_(tau_s) {
    x_ = rng.normal(sigma_);
  }
  double value() const { return x_; }
  double step(double dt, Rng& rng) {
    if (tau_ <= 0.0) {
      x_ = rng.normal(sigma_);  // white
      return x_;
    }
    const double phi = std::exp(-dt / tau_);
    x_ = phi * x_ + sigma_ * std::sqrt(std::max(0.0, 1.0 - phi * phi)) * rng.normal();
    return x_;
  }

 private:
  double sigma_ = 0.0, tau_ = 1.0, x_ = 0.0;
};

}  // namespace georeg::sim
