#include "georeg/surfel/result.h"

#include <Eigen/Eigenvalues>
#include <limits>

namespace georeg::surfel {
namespace {
constexpr double kRelEps = 1e-12;

template <int N>
Eigen::Matrix<double, N, N> pseudo_inverse(const Eigen::Matrix<double, N, N>& A) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(A);
  const auto& l = es.eigenvalues();
  const double lmax = l.cwiseAbs().maxCoeff();
  Eigen::Matrix<double, N, 1> inv = Eigen::Matrix<double, N, 1>::Zero();
  for (int i = 0; i < N; ++i)
    if (l(i) > kRelEps * lmax) inv(i) = 1.0 / l(i);
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}
}  // namespace

Eigen::Matrix3d translational_information(const Matrix6d& H_in) {
  const Matrix6d H = 0.5 * (H_in + H_in.transpose());
  const Eigen::Matrix3d Htt = H.topLeftCorner<3, 3>();
  const Eigen::Matrix3d Htr = H.topRightCorner<3, 3>();
  const Eigen::Matrix3d Hrr = H.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d S = Htt - Htr * pseudo_inverse<3>(Hrr) * Htr.transpose();
  return 0.5 * (S + S.transpose());
}

double translational_condition_number(const Matrix6d& H) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(translational_information(H));
  const Eigen::Vector3d l = es.eigenvalues();  // ascending
  if (!(l(2) > 0.0)) return std::numeric_limits<double>::infinity();
  if (l(0) <= kRelEps * l(2)) return std::numeric_limits<double>::infinity();
  return l(2) / l(0);
}

Matrix6d registration_covariance(const Matrix6d& H) {
  return pseudo_inverse<6>(Matrix6d(0.5 * (H + H.transpose())));
}

}  // namespace georeg::surfel
