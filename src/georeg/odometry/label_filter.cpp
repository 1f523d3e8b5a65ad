#include "georeg/odometry/label_filter.h"

namespace georeg::odometry {

std::vector<std::uint8_t> keep_ground_and_building(const sensors::PointCloud& cloud) {
  if (!cloud.has_label()) return std::vector<std::uint8_t>(cloud.size(), 1);
  std::vector<std::uint8_t> mask(cloud.size(), 0);
  constexpr auto kGround = static_cast<std::uint8_t>(sensors::Label::kGround);
  constexpr auto kBuilding = static_cast<std::uint8_t>(sensors::Label::kBuilding);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    mask[i] = (cloud.label[i] == kGround || cloud.label[i] == kBuilding) ? 1 : 0;
  return mask;
}

}  // namespace georeg::odometry
