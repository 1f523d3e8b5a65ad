#include "georeg/graph/sqrt_information.h"

#include <Eigen/Eigenvalues>

#include <cmath>

#include "georeg/common/error.h"

namespace georeg::graph {
namespace {
void check_symmetric_finite(const Eigen::MatrixXd& m, const char* what, const std::string& source,
                            const std::string& where) {
  if (m.rows() != m.cols() || m.rows() == 0)
    throw InputError(source, where, std::string("expected a square ") + what);
  if (!m.allFinite()) throw InputError(source, where, std::string(what) + " has non-finite entries");
  const double scale = m.cwiseAbs().maxCoeff();
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (scale > 0 ? scale : 1.0))
    throw InputError(source, where, std::string("expected a symmetric ") + what);
}
}  // namespace

Eigen::MatrixXd sqrt_information_from_covariance(const Eigen::MatrixXd& cov, const std::string& source,
                                                 const std::string& where) {
  check_symmetric_finite(cov, "covariance", source, where);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (cov + cov.transpose()));
  const Eigen::VectorXd l = es.eigenvalues();
  if (!(l.minCoeff() > 0.0))
    throw InputError(source, where,
                     "expected a positive definite covariance, smallest eigenvalue " + std::to_string(l.minCoeff()));
  // U = D^-1/2 V^T: U^T U = V D^-1 V^T = cov^-1.
  return l.cwiseSqrt().cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
}

Eigen::MatrixXd covariance_from_information(const Eigen::MatrixXd& H, const Eigen::VectorXd& floor_variance,
                                            double unobserved_variance, const std::string& source,
                                            const std::string& where) {
  check_symmetric_finite(H, "information matrix", source, where);
  if (floor_variance.size() != H.rows())
    throw InputError(source, where, "floor size differs from the information matrix size");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H + H.transpose()));
  const Eigen::VectorXd l = es.eigenvalues();
  const double lmax = l.maxCoeff();
  if (l.minCoeff() < -1e-9 * std::abs(lmax))
    throw InputError(source, where, "information matrix is not positive semi-definite, eigenvalue " +
                                        std::to_string(l.minCoeff()));
  Eigen::VectorXd var(l.size());
  for (Eigen::Index i = 0; i < l.size(); ++i)
    var[i] = (lmax > 0.0 && l[i] > 1e-12 * lmax) ? 1.0 / l[i] : unobserved_variance;
  Eigen::MatrixXd cov = es.eigenvectors() * var.asDiagonal() * es.eigenvectors().transpose();
  cov.diagonal() += floor_variance;
  return 0.5 * (cov + cov.transpose());
}

}  // namespace georeg::graph
