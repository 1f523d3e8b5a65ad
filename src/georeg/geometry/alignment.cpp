#include "georeg/geometry/alignment.h"

#include <stdexcept>

namespace georeg::geometry {

Alignment align_umeyama(std::span<const Eigen::Vector3d>, std::span<const Eigen::Vector3d>,
                        std::span<const double>, const AlignmentConfig&, const std::string&) {
  throw std::logic_error("align_umeyama: being implemented");
}
Alignment align_yaw_xy(std::span<const Eigen::Vector3d>, std::span<const Eigen::Vector3d>,
                       std::span<const double>, const AlignmentConfig&, const std::string&) {
  throw std::logic_error("align_yaw_xy: being implemented");
}
Alignment align_robust(AlignmentModel, std::span<const Eigen::Vector3d>,
                       std::span<const Eigen::Vector3d>, std::span<const double>,
                       const AlignmentConfig&, const std::string&) {
  throw std::logic_error("align_robust: being implemented");
}
double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace georeg::geometry
