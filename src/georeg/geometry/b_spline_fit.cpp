// Least-squares fit of a CubicBSpline to timestamped pose samples.
//
// The split representation decouples the problem: positions are linear in the
// position knots (one banded normal-equation solve), rotations depend on the
// rotation knots only (Gauss-Newton with CubicBSpline::rotation's Jacobians).
// Both normal matrices are block-banded (a sample touches 4 consecutive
// knots), accumulated in band form and solved with a sparse LDL^T.
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/geometry/b_spline.h"

namespace georeg::geometry {
namespace {

constexpr int kBand = kSplineOrder;  // blocks (k, k + o), o = 0..3

/// Symmetric block-banded normal equations H x = g with B x B blocks.
template <int B>
struct BandedNormalEquations {
  using Block = Eigen::Matrix<double, B, B>;
  using Vec = Eigen::Matrix<double, B, 1>;
  std::size_t n;
  std::vector<std::array<Block, kBand>> H;  // H[k][o] = block (k, k+o)
  std::vector<Vec> g;
  explicit BandedNormalEquations(std::size_t num_knots)
      : n(num_knots), H(num_knots), g(num_knots, Vec::Zero()) {
    for (auto& row : H)
      for (auto& b : row) b.setZero();
  }
  /// Adds J_a^T J_b for the residual block with Jacobian blocks J[a] on knot first + a.
  template <int R, std::size_t M>
  void add(std::size_t first, const std::array<Eigen::Matrix<double, R, B>, M>& J,
           const Eigen::Matrix<double, R, 1>& r, double weight) {
    for (std::size_t a = 0; a < M; ++a) {
      g[first + a] += weight * J[a].transpose() * r;
      for (std::size_t b = a; b < M; ++b) H[first + a][b - a] += weight * J[a].transpose() * J[b];
    }
  }
  /// Solves H x = -g; returns false when H is not positive definite.
  bool solve(std::vector<Vec>& x) const {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(n * kBand * B * B * 2);
    for (std::size_t k = 0; k < n; ++k) {
      for (int o = 0; o < kBand && k + o < n; ++o) {
        const Block& blk = H[k][o];
        for (int r = 0; r < B; ++r)
          for (int c = 0; c < B; ++c) {
            const auto row = static_cast<int>(B * k + r), col = static_cast<int>(B * (k + o) + c);
            if (o == 0 && c < r) continue;
            trip.emplace_back(row, col, blk(r, c));
            if (row != col) trip.emplace_back(col, row, blk(r, c));
          }
      }
    }
    const auto dim = static_cast<Eigen::Index>(B * n);
    Eigen::SparseMatrix<double> A(dim, dim);
    A.setFromTriplets(trip.begin(), trip.end());
    Eigen::VectorXd rhs(dim);
    for (std::size_t k = 0; k < n; ++k) rhs.segment<B>(static_cast<Eigen::Index>(B * k)) = -g[k];
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if (ldlt.info() != Eigen::Success) return false;
    const Eigen::VectorXd sol = ldlt.solve(rhs);
    if (ldlt.info() != Eigen::Success || !sol.allFinite()) return false;
    if (ldlt.vectorD().minCoeff() <= 0.0) return false;
    x.resize(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = sol.segment<B>(static_cast<Eigen::Index>(B * k));
    return true;
  }
};

void check_samples(std::span<const PoseSample> samples, const SplineFitConfig& cfg,
                   const std::string& source) {
  if (!std::isfinite(cfg.dt_s) || !(cfg.dt_s > 0.0)) {
    throw InputError(source, InputError::field("dt_s"), "expected a knot spacing > 0 s");
  }
  if (!(cfg.smoothness_weight >= 0.0)) {
    throw InputError(source, InputError::field("smoothness_weight"), "expected >= 0");
  }
  if (samples.size() < 2) {
    throw InputError(source, "samples", "expected at least 2 pose samples, got " +
                                            std::to_string(samples.size()));
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const PoseSample& s = samples[k];
    const std::string where = "sample " + std::to_string(k);
    if (!std::isfinite(s.t) || !s.pose.t.allFinite() || !s.pose.q.coeffs().allFinite()) {
      throw InputError(source, where, "expected finite time, position and quaternion");
    }
    if (std::abs(s.pose.q.norm() - 1.0) > 1e-3) {
      throw InputError(source, where, "expected a unit quaternion, norm " + std::to_string(s.pose.q.norm()));
    }
    if (k > 0 && !(s.t > samples[k - 1].t)) {
      std::ostringstream os;
      os.precision(17);
      os << "expected strictly increasing times, got t=" << s.t << " after t=" << samples[k - 1].t;
      throw InputError(source, where, os.str());
    }
  }
}

/// Sample pose at time t by geodesic interpolation of rotations and linear of positions.
SE3d interpolate_samples(std::span<const PoseSample> samples, double t) {
  if (t <= samples.front().t) return samples.front().pose;
  if (t >= samples.back().t) return samples.back().pose;
  const auto it = std::upper_bound(samples.begin(), samples.end(), t,
                                   [](double v, const PoseSample& s) { return v < s.t; });
  const PoseSample& b = *it;
  const PoseSample& a = *(it - 1);
  const double s = (t - a.t) / (b.t - a.t);
  return SE3d(so3::interpolate(a.pose.q, b.pose.q, s), (1.0 - s) * a.pose.t + s * b.pose.t);
}

/// Sum of squared rotation residuals (samples + smoothness).
double rotation_cost(const CubicBSpline& spline, std::span<const PoseSample> samples, double lambda) {
  double cost = 0.0;
  for (const PoseSample& s : samples) {
    cost += so3::log(Eigen::Quaterniond(s.pose.q.conjugate() * spline.rotation(s.t))).squaredNorm();
  }
  if (lambda > 0.0) {
    for (std::size_t k = 1; k + 1 < spline.num_knots(); ++k) {
      const Eigen::Quaterniond q0 = spline.knot(k - 1).q, q1 = spline.knot(k).q, q2 = spline.knot(k + 1).q;
      const Eigen::Vector3d d1 = so3::log(Eigen::Quaterniond(q0.conjugate() * q1));
      const Eigen::Vector3d d2 = so3::log(Eigen::Quaterniond(q1.conjugate() * q2));
      cost += lambda * (d2 - d1).squaredNorm();
    }
  }
  return cost;
}

void fit_positions(CubicBSpline& spline, std::span<const PoseSample> samples, double lambda,
                   const std::string& source) {
  const std::size_t n = spline.num_knots();
  // Unknowns: the 3 coordinates share the scalar normal matrix; solve them as 3 B=1 systems
  // via one B=3 system with block-diagonal blocks (I (x) H).
  BandedNormalEquations<3> ne(n);
  for (const PoseSample& s : samples) {
    PositionJacobian J;
    const Eigen::Vector3d r = spline.position(s.t, &J) - s.pose.t;
    std::array<Eigen::Matrix3d, kSplineOrder> Jb;
    for (int j = 0; j < kSplineOrder; ++j) Jb[j] = J.weight[j] * Eigen::Matrix3d::Identity();
    ne.add<3, kSplineOrder>(J.first_knot, Jb, r, 1.0);
  }
  if (lambda > 0.0) {
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const Eigen::Vector3d r = spline.knot(k - 1).t - 2.0 * spline.knot(k).t + spline.knot(k + 1).t;
      const std::array<Eigen::Matrix3d, 3> Jb = {Eigen::Matrix3d::Identity(), -2.0 * Eigen::Matrix3d::Identity(),
                                                 Eigen::Matrix3d::Identity()};
      ne.add<3, 3>(k - 1, Jb, r, lambda);
    }
  }
  std::vector<Eigen::Vector3d> dx;
  if (!ne.solve(dx)) {
    throw InputError(source, InputError::field("smoothness_weight"),
                     "position knots not determined (knot spans without samples); expected a "
                     "smoothness_weight > 0 or denser samples");
  }
  for (std::size_t k = 0; k < n; ++k) {
    SE3d knot = spline.knot(k);
    knot.t += dx[k];
    spline.set_knot(k, knot);
  }
}

int fit_rotations(CubicBSpline& spline, std::span<const PoseSample> samples, const SplineFitConfig& cfg,
                  const std::string& source) {
  const std::size_t n = spline.num_knots();
  const double lambda = cfg.smoothness_weight;
  double cost = rotation_cost(spline, samples, lambda);
  int it = 0;
  for (; it < cfg.max_iterations; ++it) {
    BandedNormalEquations<3> ne(n);
    for (const PoseSample& s : samples) {
      RotationJacobian J;
      const Eigen::Quaterniond R = spline.rotation(s.t, &J);
      // r = Log(R_s^-1 R(t)); R(t) <- R(t) Exp(eps) gives dr = J_r^-1(r) eps.
      const Eigen::Vector3d r = so3::log(Eigen::Quaterniond(s.pose.q.conjugate() * R));
      const Eigen::Matrix3d Jr_inv = so3::right_jacobian_inv(r);
      std::array<Eigen::Matrix3d, kSplineOrder> Jb;
      for (int j = 0; j < kSplineOrder; ++j) Jb[j] = Jr_inv * J.d_rot[j];
      ne.add<3, kSplineOrder>(J.first_knot, Jb, r, 1.0);
    }
    if (lambda > 0.0) {
      for (std::size_t k = 1; k + 1 < n; ++k) {
        // r = d_{k+1} - d_k, d_{k+1} = Log(R_k^-1 R_{k+1}), d_k = Log(R_{k-1}^-1 R_k).
        const Eigen::Quaterniond q0 = spline.knot(k - 1).q, q1 = spline.knot(k).q, q2 = spline.knot(k + 1).q;
        const Eigen::Vector3d d1 = so3::log(Eigen::Quaterniond(q0.conjugate() * q1));
        const Eigen::Vector3d d2 = so3::log(Eigen::Quaterniond(q1.conjugate() * q2));
        const std::array<Eigen::Matrix3d, 3> Jb = {
            so3::left_jacobian_inv(d1),
            Eigen::Matrix3d(-so3::left_jacobian_inv(d2) - so3::right_jacobian_inv(d1)),
            so3::right_jacobian_inv(d2)};
        ne.add<3, 3>(k - 1, Jb, Eigen::Vector3d(d2 - d1), lambda);
      }
    }
    std::vector<Eigen::Vector3d> delta;
    if (!ne.solve(delta)) {
      throw InputError(source, InputError::field("smoothness_weight"),
                       "rotation knots not determined (knot spans without samples); expected a "
                       "smoothness_weight > 0 or denser samples");
    }
    // Apply with step halving if the cost goes up (Gauss-Newton far from the minimum).
    const CubicBSpline before = spline;
    double step = 1.0, max_update = 0.0;
    for (int halving = 0; halving < 8; ++halving, step *= 0.5) {
      spline = before;
      max_update = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        SE3d knot = spline.knot(k);
        knot.q = knot.q * so3::exp(Eigen::Vector3d(step * delta[k]));
        spline.set_knot(k, knot);
        max_update = std::max(max_update, step * delta[k].norm());
      }
      const double new_cost = rotation_cost(spline, samples, lambda);
      if (new_cost <= cost) {
        cost = new_cost;
        break;
      }
      if (halving == 7) {
        spline = before;  // no descent: at the minimum to numerical precision
        return it + 1;
      }
    }
    if (max_update < cfg.tolerance_rad) return it + 1;
  }
  return it;
}

}  // namespace

SplineFitResult fit_spline(std::span<const PoseSample> samples, const SplineFitConfig& config,
                           const std::string& source) {
  check_samples(samples, config, source);
  const double t0 = samples.front().t, t_last = samples.back().t;
  const double dt = config.dt_s;
  auto segments = static_cast<std::size_t>(std::max(1.0, std::ceil((t_last - t0) / dt)));
  while (t0 + static_cast<double>(segments) * dt < t_last) ++segments;
  const std::size_t n = segments + 3;

  // Initial knots: knot k sits near t0 + (k - 1) dt (b_spline.h).
  std::vector<SE3d> knots(n);
  for (std::size_t k = 0; k < n; ++k) {
    knots[k] = interpolate_samples(samples, t0 + (static_cast<double>(k) - 1.0) * dt);
    knots[k].t.setZero();  // positions are solved exactly from zero
  }
  SplineFitResult result{CubicBSpline(t0, dt, knots), 0, 0.0, 0.0};
  fit_positions(result.spline, samples, config.smoothness_weight, source);
  result.iterations = fit_rotations(result.spline, samples, config, source);

  double sr = 0.0, sp = 0.0;
  for (const PoseSample& s : samples) {
    const SE3d T = result.spline.pose(s.t);
    sr += so3::log(Eigen::Quaterniond(s.pose.q.conjugate() * T.q)).squaredNorm();
    sp += (T.t - s.pose.t).squaredNorm();
  }
  result.rms_rotation_rad = std::sqrt(sr / static_cast<double>(samples.size()));
  result.rms_position_m = std::sqrt(sp / static_cast<double>(samples.size()));
  return result;
}

}  // namespace georeg::geometry
