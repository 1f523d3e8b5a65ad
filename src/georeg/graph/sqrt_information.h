#pragma once
// Square-root information U (U^T U = Sigma^-1) of a residual's covariance, as
// every cost functor whitens with it ([P] III-E: d^T Sigma^-1 d).
#include <Eigen/Core>

#include <string>

namespace georeg::graph {

/// U with U^T U = cov^-1. cov must be finite, symmetric and positive definite;
/// otherwise throws georeg::InputError(source, where, ...).
Eigen::MatrixXd sqrt_information_from_covariance(const Eigen::MatrixXd& cov, const std::string& source,
                                                 const std::string& where);

/// Covariance from an information matrix H (finite, symmetric, positive
/// semi-definite): V diag(1/lambda) V^T, with directions H does not observe
/// (lambda <= 1e-12 lambda_max, or all when H = 0) given unobserved_variance,
/// plus the diagonal floor. Throws InputError for non-finite or negative-definite H.
Eigen::MatrixXd covariance_from_information(const Eigen::MatrixXd& H, const Eigen::VectorXd& floor_variance,
                                            double unobserved_variance, const std::string& source,
                                            const std::string& where);

}  // namespace georeg::graph
