#include "georeg/sensors/point_cloud.h"

#include <stdexcept>

namespace georeg::sensors {

const char* label_name(Label l) {
  switch (l) {
    case Label::kUnknown: return "unknown";
    case Label::kGround: return "ground";
    case Label::kBuilding: return "building";
    case Label::kVegetation: return "vegetation";
    case Label::kPerson: return "person";
    case Label::kVehicle: return "vehicle";
    case Label::kOther: return "other";
  }
  return "invalid";
}

void PointCloud::reserve(std::size_t n) {
  xyz.reserve(n);
  time_s.reserve(n);
  ring.reserve(n);
  intensity.reserve(n);
  label.reserve(n);
}

void PointCloud::clear() {
  xyz.clear();
  time_s.clear();
  ring.clear();
  intensity.clear();
  label.clear();
}

void PointCloud::push_back_from(const PointCloud& o, std::size_t i) {
  xyz.push_back(o.xyz[i]);
  if (o.has_time()) time_s.push_back(o.time_s[i]);
  if (o.has_ring()) ring.push_back(o.ring[i]);
  if (o.has_intensity()) intensity.push_back(o.intensity[i]);
  if (o.has_label()) label.push_back(o.label[i]);
}

void PointCloud::check_consistent() const {
  auto check = [&](std::size_t n, const char* name) {
    if (n != 0 && n != xyz.size()) {
      throw std::invalid_argument(std::string("point cloud field '") + name + "' has " +
                                  std::to_string(n) + " entries, expected " +
                                  std::to_string(xyz.size()) + " (one per point)");
    }
  };
  check(time_s.size(), "time");
  check(ring.size(), "ring");
  check(intensity.size(), "intensity");
  check(label.size(), "label");
}

std::size_t PointCloud::drop_non_finite() {
  PointCloud kept;
  kept.reserve(size());
  for (std::size_t i = 0; i < size(); ++i) {
    if (xyz[i].allFinite()) kept.push_back_from(*this, i);
  }
  const std::size_t removed = size() - kept.size();
  if (removed) *this = std::move(kept);
  return removed;
}

}  // namespace georeg::sensors
