#include "georeg/odometry/local_map.h"

#include <utility>

#include "georeg/odometry/label_filter.h"
#include "georeg/odometry/voxel_grid.h"

namespace georeg::odometry {

std::size_t LocalMap::num_points() const {
  std::size_t n = 0;
  for (const auto& s : scans) n += s.points_odom.size();
  return n;
}

LocalMapBuilder::LocalMapBuilder(LocalMapConfig config) : config_(std::move(config)) {
  surfel::validate(config_.surfels);
}

std::optional<LocalMap> LocalMapBuilder::add(std::size_t index, double stamp, const Eigen::Isometry3d& T,
                                             const sensors::PointCloud& points_body,
                                             const Eigen::Vector3d& lidar_origin_body) {
  const Eigen::Vector3d pos = T.translation();
  if (!open_) {
    open_.emplace();
    open_->surfels = surfel::SurfelMap(config_.surfels);
    open_->t_begin = stamp;
    has_last_added_ = false;
    point_sum_.setZero();
    point_count_ = 0;
  } else if (has_last_pose_) {
    open_->path_length_m += (pos - last_pos_).norm();
  }
  last_pos_ = pos;
  has_last_pose_ = true;
  LocalMap& m = *open_;
  ++m.scans_offered;

  // [P] III-B: add only after moving more than τ since the last added scan.
  if (!has_last_added_ || (pos - last_added_pos_).norm() > config_.tau_m) {
    const std::vector<std::uint8_t> keep = keep_ground_and_building(points_body);
    std::vector<Eigen::Vector3f> kept;
    kept.reserve(points_body.size());
    for (std::size_t i = 0; i < points_body.size(); ++i)
      if (keep[i]) kept.push_back(points_body.xyz[i]);
    const std::vector<std::size_t> idx = voxel_downsample_indices(kept, config_.points_voxel_m);
    LocalMapScan s;
    s.index = index;
    s.stamp = stamp;
    s.T_odom_body = T;
    s.origin_odom = T * lidar_origin_body;
    s.points_odom.reserve(idx.size());
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    for (std::size_t i : idx) {
      const Eigen::Vector3f p = R * kept[i] + t;
      s.points_odom.push_back(p);
      point_sum_ += p.cast<double>();
    }
    point_count_ += idx.size();
    if (points_body.has_label()) {
      constexpr auto kGround = static_cast<std::uint8_t>(sensors::Label::kGround);
      std::vector<Eigen::Vector3f> ground;
      for (std::size_t i = 0; i < points_body.size(); ++i)
        if (points_body.label[i] == kGround) ground.push_back(points_body.xyz[i]);
      for (std::size_t i : voxel_downsample_indices(ground, config_.points_voxel_m))
        m.ground_points_odom.push_back(R * ground[i] + t);
    }
    m.surfels.add(s.points_odom, Eigen::Isometry3d::Identity());
    m.scans.push_back(std::move(s));
    m.t_end = stamp;
    last_added_pos_ = pos;
    has_last_added_ = true;
  }
  if (m.path_length_m >= config_.max_path_length_m || stamp - m.t_begin >= config_.max_duration_s) return close();
  return std::nullopt;
}

std::optional<LocalMap> LocalMapBuilder::finish() {
  if (!open_) return std::nullopt;
  return close();
}

std::optional<LocalMap> LocalMapBuilder::close() {
  LocalMap m = std::move(*open_);
  open_.reset();
  has_last_pose_ = false;  // the next map's path starts at its own first scan
  if (m.scans.size() < config_.min_scans || m.scans.empty()) {
    ++dropped_;
    return std::nullopt;
  }
  const LocalMapScan& ref = m.scans[m.scans.size() / 2];
  m.t_ref = ref.stamp;
  m.ref_scan_index = ref.index;
  m.T_odom_body_ref = ref.T_odom_body;
  if (point_count_ > 0) m.center_odom = point_sum_ / static_cast<double>(point_count_);
  m.surfels.finalize();
  m.id = next_id_++;
  return m;
}

}  // namespace georeg::odometry
