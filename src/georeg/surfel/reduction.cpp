#include "georeg/surfel/reduction.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "georeg/surfel/factor.h"
#include <cmath>

namespace georeg::surfel {
namespace {
constexpr std::size_t kGrain = 1024;
Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}
}  // namespace

LinearSystem linearize(const std::vector<Surfel>& scene, const std::vector<Surfel>& model,
                       const std::vector<Association>& assoc, const Eigen::Isometry3d& T,
                       const RobustKernelConfig& kernel) {
  LinearSystem sys = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, assoc.size(), kGrain), LinearSystem{},
      [&](const tbb::blocked_range<std::size_t>& range, LinearSystem acc) {
        // J = R [I, −[μ_s]×] (factor.h), so with W' = Rᵀ W R and g = Rᵀ W r:
        //   JᵀWJ = AᵀW'A and JᵀWr = Aᵀg with A = [I, −[μ]×].
        // The upper triangle of H is accumulated blockwise, mirrored at the end.
        const Eigen::Matrix3d R = T.linear();
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const Association& a = assoc[k];
          const Eigen::Vector3d& mu = scene[a.scene].mean;
          const Eigen::Vector3d r = surfel_residual(T, mu, model[a.model].mean);
          const Eigen::Vector3d Wr = a.W * r;
          const double e2 = r.dot(Wr);
          const double omega = a.weight * robust_weight(kernel, e2);
          const Eigen::Matrix3d Wp = omega * (R.transpose() * a.W * R);
          const Eigen::Vector3d g = omega * (R.transpose() * Wr);
          const Eigen::Matrix3d M = hat(mu);
          const Eigen::Matrix3d WpM = Wp * M;
          acc.H.topLeftCorner<3, 3>() += Wp;
          acc.H.topRightCorner<3, 3>() -= WpM;
          acc.H.bottomRightCorner<3, 3>().noalias() += M.transpose() * WpM;
          acc.b.head<3>() += g;
          acc.b.tail<3>().noalias() += M * g;  // (−[μ]×)ᵀ g = [μ]× g
          acc.cost += 0.5 * a.weight * robust_rho(kernel, e2);
          ++acc.num_factors;
        }
        return acc;
      },
      [](LinearSystem x, const LinearSystem& y) {
        x.H += y.H;
        x.b += y.b;
        x.cost += y.cost;
        x.num_factors += y.num_factors;
        return x;
      });
  sys.H.bottomLeftCorner<3, 3>() = sys.H.topRightCorner<3, 3>().transpose();
  return sys;
}

double evaluate_cost(const std::vector<Surfel>& scene, const std::vector<Surfel>& model,
                     const std::vector<Association>& assoc, const Eigen::Isometry3d& T,
                     const RobustKernelConfig& kernel) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, assoc.size(), kGrain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& range, double acc) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const Association& a = assoc[k];
          const Eigen::Vector3d r = surfel_residual(T, scene[a.scene].mean, model[a.model].mean);
          acc += 0.5 * a.weight * robust_rho(kernel, r.dot(a.W * r));
        }
        return acc;
      },
      [](double x, double y) { return x + y; });
}

Matrix6d geometric_information(const std::vector<Surfel>& scene, const std::vector<Surfel>& model,
                               const std::vector<Association>& assoc, const Eigen::Isometry3d& T,
                               const RobustKernelConfig& kernel, double max_normal_ratio,
                               double max_normal_angle_rad, bool scene_has_shape) {
  const Eigen::Matrix3d R = T.linear();
  const double cos_max_angle = std::cos(max_normal_angle_rad);
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, assoc.size(), kGrain), Matrix6d(Matrix6d::Zero()),
      [&](const tbb::blocked_range<std::size_t>& range, Matrix6d H) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          const Association& a = assoc[k];
          const Surfel& s = scene[a.scene];
          const Surfel& m = model[a.model];
          // Both surfels planar and facing the same way: an observation of one plane.
          if (!(m.eigenvalues(0) <= max_normal_ratio * m.eigenvalues(1))) continue;
          if (scene_has_shape) {
            if (!(s.eigenvalues(0) <= max_normal_ratio * s.eigenvalues(1))) continue;
            if (std::abs(m.normal.dot(R * s.normal)) < cos_max_angle) continue;
          }
          const Eigen::Vector3d r = surfel_residual(T, s.mean, m.mean);
          const double omega = a.weight * robust_weight(kernel, r.dot(a.W * r));
          const Eigen::Vector3d& n = m.normal;
          const double var_n = n.dot(surfel_combined_covariance(R, s.cov_reg, m.cov_reg) * n);
          const Eigen::Matrix<double, 1, 6> Jn = n.transpose() * surfel_jacobian(T, s.mean);
          H.noalias() += (omega / var_n) * Jn.transpose() * Jn;
        }
        return H;
      },
      [](Matrix6d x, const Matrix6d& y) {
        x += y;
        return x;
      });
}

}  // namespace georeg::surfel
