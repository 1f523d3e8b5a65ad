#include "georeg/pipeline/georeferenced_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "georeg/common/log.h"
#include "georeg/filter/semantic_filter.h"
#include "georeg/filter/voxel_hash.h"
#include "georeg/odometry/deskew.h"

namespace georeg::pipeline {
namespace {

Eigen::Isometry3d isometry(const sensors::StampedPose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.q.normalized().toRotationMatrix();
  T.translation() = p.p;
  return T;
}

/// Index of the pose stamped t (within 1 µs), or -1.
long pose_index(const sensors::Trajectory& poses, double t) {
  constexpr double kStampMatchS = 1e-6;  // poses are written at the scan stamps themselves
  const auto it = std::lower_bound(poses.begin(), poses.end(), t - kStampMatchS,
                                   [](const sensors::StampedPose& s, double x) { return s.t < x; });
  if (it == poses.end() || std::abs(it->t - t) > kStampMatchS) return -1;
  return static_cast<long>(it - poses.begin());
}

}  // namespace

sensors::PointCloud build_georeferenced_map(const io::Dataset& ds, const sensors::Trajectory& poses,
                                            const MapConfig& cfg, MapStats* stats_out,
                                            const std::function<void(std::size_t, std::size_t)>& progress,
                                            std::vector<Eigen::Vector3f>* sensor_origins) {
  if (sensor_origins) sensor_origins->clear();
  if (!(cfg.voxel_m > 0.0) || cfg.scan_stride == 0 || cfg.max_range_m < cfg.min_range_m)
    throw std::invalid_argument("map: voxel_m must be > 0, scan_stride >= 1, max_range_m >= min_range_m");
  Stopwatch sw;
  MapStats st;
  filter::FilterConfig fcfg = cfg.filter;
  fcfg.mode = filter::FilterMode::kGeometric;
  const Eigen::Isometry3d T_body_lidar = ds.info.lidar.T_body_lidar.isometry();
  const float inv_voxel = static_cast<float>(1.0 / cfg.voxel_m);
  const double r2_min = cfg.min_range_m * cfg.min_range_m, r2_max = cfg.max_range_m * cfg.max_range_m;

  sensors::PointCloud map;
  filter::VoxelHash voxels;
  const std::size_t n = ds.num_scans();
  for (std::size_t i = 0; i < n; i += cfg.scan_stride) {
    if (progress) progress(i, n);
    const long k = pose_index(poses, ds.scans[i].stamp);
    if (k < 0) {
      ++st.scans_without_pose;
      continue;
    }
    const sensors::Scan scan = ds.load_scan(i);
    sensors::PointCloud cloud = scan.cloud;
    st.points_in += cloud.size();
    st.points_non_finite += cloud.drop_non_finite();
    // Range crop in the lidar frame (the sensor origin).
    {
      std::vector<std::uint8_t> keep(cloud.size());
      for (std::size_t j = 0; j < cloud.size(); ++j) {
        const double r2 = cloud.xyz[j].cast<double>().squaredNorm();
        keep[j] = r2 >= r2_min && r2 <= r2_max;
      }
      const std::size_t before = cloud.size();
      cloud = filter::apply_mask(cloud, keep);
      st.points_cropped += before - cloud.size();
    }
    if (cloud.empty()) continue;
    // Deskew: constant velocity from this scan's pose to the next one; the
    // last scan continues the motion of the previous pair.
    const std::size_t ku = std::size_t(k);
    const Eigen::Isometry3d T_map_b0 = isometry(poses[ku]);
    const double sweep_end = poses[ku].t + 1.0 / ds.info.lidar.rate_hz;
    odometry::ScanMotion motion = odometry::ScanMotion::identity(poses[ku].t);
    if (ku + 1 < poses.size()) {
      motion = odometry::interpolated_motion(T_map_b0, poses[ku].t, isometry(poses[ku + 1]), poses[ku + 1].t,
                                             std::max(sweep_end, poses[ku + 1].t));
    } else if (ku >= 1) {
      const double dt = poses[ku].t - poses[ku - 1].t;
      const Eigen::Isometry3d T_next = T_map_b0 * (isometry(poses[ku - 1]).inverse() * T_map_b0);
      motion = odometry::interpolated_motion(T_map_b0, poses[ku].t, T_next, poses[ku].t + dt,
                                             std::max(sweep_end, poses[ku].t + dt));
    }
    sensors::PointCloud body = odometry::deskew(cloud, T_body_lidar, motion);
    if (!body.has_label()) {
      if (cfg.classify_unlabelled) {
        const Eigen::Vector3f up = (T_map_b0.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>();
        const auto labels = filter::classify(body, up, fcfg);
        body.label.resize(labels.size());
        for (std::size_t j = 0; j < labels.size(); ++j) body.label[j] = static_cast<std::uint8_t>(labels[j]);
        ++st.labelled_by_classifier;
      } else {
        body.label.assign(body.size(), static_cast<std::uint8_t>(sensors::Label::kUnknown));
      }
    }
    const Eigen::Matrix3f R = T_map_b0.linear().cast<float>();
    const Eigen::Vector3f t = T_map_b0.translation().cast<float>();
    const Eigen::Vector3f lidar_origin = (T_map_b0 * T_body_lidar.translation()).cast<float>();
    for (std::size_t j = 0; j < body.size(); ++j) {
      const Eigen::Vector3f p = R * body.xyz[j] + t;
      const Eigen::Vector3i v = filter::voxel_coord(p, inv_voxel);
      if (!filter::voxel_coord_in_range(v)) continue;
      const std::size_t before = voxels.size();
      voxels.insert(filter::voxel_key(v));
      if (voxels.size() == before) continue;  // voxel already has its point
      map.xyz.push_back(p);
      if (sensor_origins) sensor_origins->push_back(lidar_origin);
      map.label.push_back(body.label[j]);
      if (body.has_intensity()) map.intensity.push_back(body.intensity[j]);
    }
    if (!map.intensity.empty() && map.intensity.size() != map.xyz.size()) map.intensity.clear();  // mixed inputs
    ++st.scans_used;
  }
  if (progress) progress(n, n);
  st.points_out = map.size();
  st.seconds = sw.seconds();
  if (stats_out) *stats_out = st;
  return map;
}

}  // namespace georeg::pipeline
