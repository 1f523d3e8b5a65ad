#include "georeg/odometry/keyframe_map.h"

#include <cmath>

namespace georeg::odometry {

bool is_new_keyframe(const Eigen::Isometry3d& T_last, const Eigen::Isometry3d& T, const KeyframeConfig& c) {
  const Eigen::Isometry3d d = T_last.inverse() * T;
  const double angle_deg = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI;
  return d.translation().norm() >= c.min_translation_m || angle_deg >= c.min_rotation_deg;
}

KeyframeMap::KeyframeMap(const KeyframeConfig& config) : config_(config), map_(config_.map) {
  surfel::validate(config_.map);
}

std::size_t KeyframeMap::add(Keyframe kf) {
  kf.id = next_id_++;
  keyframes_.push_back(std::move(kf));
  const auto window = static_cast<std::size_t>(std::max(config_.window, 1));
  const auto limit = window + static_cast<std::size_t>(std::max(config_.slack, 0));
  if (keyframes_.size() > limit) {
    while (keyframes_.size() > window) keyframes_.pop_front();
    rebuild();
  } else {
    const Keyframe& k = keyframes_.back();
    map_.add(k.points_body, k.T_odom_body);
    map_.finalize();
  }
  return keyframes_.back().id;
}

void KeyframeMap::replace_points(std::size_t id, std::vector<Eigen::Vector3f> points_body) {
  for (auto& k : keyframes_)
    if (k.id == id) k.points_body = std::move(points_body);
  rebuild();
}

void KeyframeMap::rebuild() {
  map_.clear();
  for (const auto& k : keyframes_) map_.add(k.points_body, k.T_odom_body);
  map_.finalize();
  ++rebuilds_;
}

}  // namespace georeg::odometry
