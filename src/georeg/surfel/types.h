#pragma once
// Small fixed-size types shared by the registration files.
#include <Eigen/Core>

namespace georeg::surfel {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix36d = Eigen::Matrix<double, 3, 6>;

}  // namespace georeg::surfel
