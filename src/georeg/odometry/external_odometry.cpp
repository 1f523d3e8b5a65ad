#include "georeg/odometry/external_odometry.h"

#include <algorithm>
#include <cmath>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/odometry/deskew.h"

namespace georeg::odometry {

std::optional<Eigen::Isometry3d> interpolate_pose(const sensors::Trajectory& traj, double t, double max_gap_s) {
  if (traj.empty() || !(t >= traj.front().t) || !(t <= traj.back().t)) return std::nullopt;
  auto it = std::lower_bound(traj.begin(), traj.end(), t,
                             [](const sensors::StampedPose& p, double x) { return p.t < x; });
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (it->t == t) {
    T.linear() = it->q.normalized().toRotationMatrix();
    T.translation() = it->p;
    return T;
  }
  const sensors::StampedPose& b = *it;
  const sensors::StampedPose& a = *(it - 1);
  if (b.t - a.t > max_gap_s) return std::nullopt;
  const double s = (t - a.t) / (b.t - a.t);
  T.linear() = a.q.normalized().slerp(s, b.q.normalized()).toRotationMatrix();
  T.translation() = (1.0 - s) * a.p + s * b.p;
  return T;
}

ExternalOdometry::ExternalOdometry(sensors::Trajectory poses, std::string source, ExternalOdometryConfig config,
                                   KeyframeConfig keyframes, ScanPreparationConfig scan, bool deskew,
                                   const Eigen::Isometry3d& T_body_lidar, const std::vector<sensors::ImuSample>& imu,
                                   const sensors::ImuNoise& noise, sensors::PreintegrationOptions preintegration)
    : poses_(std::move(poses)),
      source_(std::move(source)),
      config_(config),
      keyframes_(std::move(keyframes)),
      scan_(scan),
      deskew_(deskew),
      T_body_lidar_(T_body_lidar),
      imu_(imu),
      noise_(noise),
      preintegration_(preintegration) {
  if (poses_.empty()) throw InputError(source_, "", "external odometry: the trajectory has no poses");
}

ProcessedScan ExternalOdometry::process(sensors::Scan scan) {
  Stopwatch sw;
  const std::string name = "scan " + std::to_string(scan.index);
  if (has_prev_ && !(scan.stamp > prev_stamp_))
    throw InputError(name, InputError::field("stamp"),
                     "time going backwards: stamp " + std::to_string(scan.stamp) +
                         " s is not after the previous scan's " + std::to_string(prev_stamp_) + " s");
  ProcessedScan out;
  ScanOdometry& o = out.odom;
  o.index = scan.index;
  o.stamp = scan.stamp;
  const PreparationStats prep = prepare_scan(scan.cloud, scan_);
  o.points_raw = prep.input;
  o.points_non_finite = prep.non_finite;
  o.points_cropped = prep.out_of_range;
  if (scan.cloud.empty()) {
    out.skipped = true;
    out.reason = SkipReason::kEmpty;
    out.skip_reason = "empty after clean-up (" + std::to_string(prep.input) + " points)";
    return out;
  }
  const auto T = interpolate_pose(poses_, scan.stamp, config_.max_gap_s);
  if (!T) {
    out.skipped = true;
    out.reason = SkipReason::kNoPose;
    out.skip_reason = "no pose in " + source_ + " at this stamp (outside its span or in a gap)";
    return out;
  }
  // Deskew with the external trajectory over the sweep.
  float tmax = 0.0f;
  if (deskew_ && scan.cloud.has_time())
    for (float t : scan.cloud.time_s) tmax = std::max(tmax, t);
  ScanMotion motion = ScanMotion::identity(scan.stamp);
  if (tmax > 0.0f) {
    const double t_end = scan.stamp + static_cast<double>(tmax);
    const double t1 = std::min(t_end, poses_.back().t);
    if (t1 > scan.stamp)
      if (const auto T1 = interpolate_pose(poses_, t1, config_.max_gap_s))
        motion = interpolated_motion(*T, scan.stamp, *T1, t1, t_end);
  }
  DeskewStats ds;
  out.points_body = deskew(scan.cloud, T_body_lidar_, motion, &ds);
  o.time_outside = ds.time_outside;
  o.T_odom_body = *T;

  if (has_prev_ && !imu_.empty() && imu_.front().t <= prev_stamp_ && imu_.back().t >= scan.stamp) {
    o.imu = sensors::preintegrate(imu_, prev_stamp_, scan.stamp, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                  noise_, preintegration_);
    o.imu_t0 = prev_stamp_;
    const double dt = scan.stamp - prev_stamp_;
    o.v_odom = (T->translation() - T_prev_.translation()) / dt;
  }
  if (has_kf_) {
    o.has_T_o = true;
    o.ref_keyframe_id = kf_id_;
    o.ref_scan_index = kf_scan_;
    o.ref_stamp = kf_stamp_;
    o.T_o = T_kf_.inverse() * *T;
    constexpr double kDeg = M_PI / 180.0;
    o.cov_T_o.setZero();
    o.cov_T_o.diagonal().head<3>().setConstant(config_.sigma_translation_m * config_.sigma_translation_m);
    o.cov_T_o.diagonal().tail<3>().setConstant(std::pow(config_.sigma_rotation_deg * kDeg, 2));
  }
  if (!has_kf_ || is_new_keyframe(T_kf_, *T, keyframes_)) {
    o.keyframe = true;
    o.keyframe_id = kf_count_;
    kf_id_ = kf_count_++;
    kf_scan_ = scan.index;
    kf_stamp_ = scan.stamp;
    T_kf_ = *T;
    has_kf_ = true;
  }
  T_prev_ = *T;
  prev_stamp_ = scan.stamp;
  has_prev_ = true;
  o.seconds = sw.seconds();
  return out;
}

}  // namespace georeg::odometry
