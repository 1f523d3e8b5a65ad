#include "georeg/odometry/lidar_odometry.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/odometry/deskew.h"
#include "georeg/odometry/voxel_grid.h"

namespace georeg::odometry {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

/// Latest per-point time of a cleaned cloud (0 without times).
double sweep_duration(const sensors::PointCloud& c) {
  if (!c.has_time()) return 0.0;
  float m = 0.0f;
  for (float t : c.time_s) m = std::max(m, t);
  return static_cast<double>(m);
}

std::string scan_name(const sensors::Scan& s) { return "scan " + std::to_string(s.index); }

}  // namespace

LidarOdometry::LidarOdometry(const OdometryConfig& config, const Eigen::Isometry3d& T_body_lidar,
                             const std::vector<sensors::ImuSample>& imu, const sensors::ImuNoise& noise,
                             const std::vector<sensors::AttitudeSample>* attitude)
    : config_(config),
      T_body_lidar_(T_body_lidar),
      imu_(imu),
      noise_(noise),
      attitude_(attitude),
      keyframes_(config_.keyframes),
      bg_(config_.gyro_bias_init),
      ba_(config_.accel_bias_init) {}

ProcessedScan LidarOdometry::process(sensors::Scan scan) {
  Stopwatch sw;
  if (has_prev_ && !(scan.stamp > prev_stamp_))
    throw InputError(scan_name(scan), InputError::field("stamp"),
                     "time going backwards: stamp " + std::to_string(scan.stamp) +
                         " s is not after the previous scan's " + std::to_string(prev_stamp_) + " s");
  if (!std::isfinite(scan.stamp))
    throw InputError(scan_name(scan), InputError::field("stamp"), "expected a finite stamp");
  if (imu_.empty())
    throw InputError("imu", "",
                     "no IMU samples: the built-in LiDAR-inertial odometry needs imu.csv (or use external "
                     "odometry, --odometry-tum)");
  ProcessedScan out;
  ScanOdometry& o = out.odom;
  o.index = scan.index;
  o.stamp = scan.stamp;

  // 1. Clean-up.
  const PreparationStats prep = prepare_scan(scan.cloud, config_.scan);
  o.points_raw = prep.input;
  o.points_non_finite = prep.non_finite;
  o.points_cropped = prep.out_of_range;
  if (scan.cloud.empty()) {
    out.skipped = true;
    out.reason = SkipReason::kEmpty;
    out.skip_reason = "empty after clean-up (" + std::to_string(prep.input) + " points, " +
                      std::to_string(prep.non_finite) + " non-finite, " + std::to_string(prep.out_of_range) +
                      " out of range)";
    return out;
  }
  const double sweep_end = scan.stamp + (config_.deskew ? sweep_duration(scan.cloud) : 0.0);
  if (imu_.front().t > scan.stamp || imu_.back().t < sweep_end) {
    out.skipped = true;
    out.reason = SkipReason::kOutsideImu;
    out.skip_reason = "outside the IMU span [" + std::to_string(imu_.front().t) + ", " +
                      std::to_string(imu_.back().t) + "] s";
    return out;
  }

  // 2. Prediction.
  const Eigen::Vector3d g = gravity();
  NavState pred;
  if (!initialised_) {
    pred.T_odom_body.linear() = initial_attitude(imu_, scan.stamp, config_.init, attitude_).toRotationMatrix();
  } else {
    sensors::ImuPreintegration pre =
        sensors::preintegrate(imu_, prev_stamp_, scan.stamp, bg_, ba_, noise_, config_.preintegration);
    pred = predict(state_, pre, g);
    o.imu = std::move(pre);
    o.imu_t0 = prev_stamp_;
  }
  o.gyro_bias = bg_;
  o.accel_bias = ba_;

  // 3. Deskew to the body frame at the stamp.
  const Eigen::Matrix3d R_pred = pred.T_odom_body.linear();
  const ScanMotion motion =
      config_.deskew && scan.cloud.has_time()
          ? imu_scan_motion(imu_, scan.stamp, sweep_end, R_pred.transpose() * pred.v_odom, R_pred.transpose() * g,
                            bg_, ba_, config_.preintegration)
          : ScanMotion::identity(scan.stamp);
  DeskewStats ds;
  out.points_body = deskew(scan.cloud, T_body_lidar_, motion, &ds);
  o.time_outside = ds.time_outside;

  // 4. Registration against the keyframe map.
  Eigen::Isometry3d T = pred.T_odom_body;
  surfel::Matrix6d H = surfel::Matrix6d::Zero();
  if (initialised_ && !keyframes_.empty()) {
    const std::vector<Eigen::Vector3f> reg = voxel_downsample(out.points_body.xyz, config_.registration_voxel_m);
    o.points_registered = reg.size();
    surfel::RegistrationConfig rc = config_.registration;
    rc.min_associations = std::max(
        rc.min_associations, static_cast<int>(std::ceil(config_.min_association_ratio * static_cast<double>(reg.size()))));
    const surfel::RegistrationResult r =
        surfel::register_points_to_surfels(keyframes_.map(), reg, pred.T_odom_body, rc);
    o.iterations = r.iterations;
    o.associations = r.num_associations;
    const Eigen::Isometry3d corr = pred.T_odom_body.inverse() * r.T_model_scene;
    o.correction_m = corr.translation().norm();
    o.correction_deg = Eigen::AngleAxisd(corr.linear()).angle() * kRadToDeg;
    const bool used = std::any_of(r.levels.begin(), r.levels.end(), [](const auto& l) { return !l.skipped; });
    if (used && o.correction_m <= config_.max_correction_m && o.correction_deg <= config_.max_correction_deg) {
      T = r.T_model_scene;
      H = r.information;
      o.registered = true;
    } else {
      o.registration_rejected = true;
      spdlog::debug("odometry: {}: registration rejected ({} associations, correction {:.3f} m / {:.2f} deg); "
                    "IMU prediction kept",
                    scan_name(scan), r.num_associations, o.correction_m, o.correction_deg);
    }
    const Keyframe& kf = keyframes_.last();
    o.has_T_o = true;
    o.ref_keyframe_id = kf.id;
    o.ref_scan_index = kf.scan_index;
    o.ref_stamp = kf.stamp;
    o.T_o = kf.T_odom_body.inverse() * T;  // [P] III-E: T_o from the scan to its previous keyframe
    o.cov_T_o = relative_pose_covariance(H, config_.covariance);
  }

  // 5. Velocity and gyro bias.
  if (!initialised_) {
    state_ = pred;
    history_.push_back({scan.stamp, T});
  } else {
    update_velocity_and_bias(scan.stamp, T, pred.v_odom);
  }
  state_.T_odom_body = T;

  // 6. Keyframe.
  if (keyframes_.empty() || is_new_keyframe(keyframes_.last().T_odom_body, T, config_.keyframes)) {
    Keyframe kf;
    kf.scan_index = scan.index;
    kf.stamp = scan.stamp;
    kf.T_odom_body = T;
    kf.points_body = voxel_downsample(out.points_body.xyz, config_.keyframes.voxel_m);
    o.keyframe = true;
    o.keyframe_id = keyframes_.add(std::move(kf));
    if (!initialised_ && config_.redeskew_first_keyframe && config_.deskew && scan.cloud.has_time()) {
      first_raw_ = std::move(scan);
      first_sweep_end_ = sweep_end;
    }
  }
  // Once a full velocity window spans from the first scan, its velocity is reliable.
  const auto window = static_cast<std::size_t>(std::max(config_.velocity_window_scans, 1));
  if (initialised_ && first_raw_ && history_.size() >= window + 1) redeskew_first_keyframe();

  o.T_odom_body = T;
  o.v_odom = state_.v_odom;
  initialised_ = true;
  has_prev_ = true;
  prev_stamp_ = o.stamp;
  o.seconds = sw.seconds();
  return out;
}

void LidarOdometry::update_velocity_and_bias(double stamp, const Eigen::Isometry3d& T,
                                             const Eigen::Vector3d& v_pred) {
  const Eigen::Vector3d g = gravity();
  history_.push_back({stamp, T});
  const auto window = static_cast<std::size_t>(std::max(config_.velocity_window_scans, 1));
  while (history_.size() > window + 1) history_.pop_front();
  if (history_.size() < 2) {
    state_.v_odom = v_pred;
    return;
  }
  const Registered& a = history_.front();
  const sensors::ImuPreintegration pre =
      sensors::preintegrate(imu_, a.stamp, stamp, bg_, ba_, noise_, config_.preintegration);
  state_.v_odom = velocity_from_poses(a.T, T, pre, g).second;
  if (config_.estimate_gyro_bias) {
    const Eigen::Vector3d d = gyro_bias_correction(Eigen::Quaterniond(a.T.linear()), Eigen::Quaterniond(T.linear()), pre);
    if (d.allFinite()) bg_ += config_.gyro_bias_gain * d;
    if (bg_.norm() > config_.max_gyro_bias) bg_ *= config_.max_gyro_bias / bg_.norm();
  }
}

void LidarOdometry::redeskew_first_keyframe() {
  // history_.front() is the first scan (it defines the odom origin).
  const Registered& a = history_.front();
  const Registered& b = history_.back();
  const sensors::ImuPreintegration pre =
      sensors::preintegrate(imu_, a.stamp, b.stamp, bg_, ba_, noise_, config_.preintegration);
  const Eigen::Vector3d v0 = velocity_from_poses(a.T, b.T, pre, gravity()).first;
  const Eigen::Matrix3d R0 = a.T.linear();
  const ScanMotion m = imu_scan_motion(imu_, first_raw_->stamp, first_sweep_end_, R0.transpose() * v0,
                                       R0.transpose() * gravity(), bg_, ba_, config_.preintegration);
  const sensors::PointCloud pts = deskew(first_raw_->cloud, T_body_lidar_, m);
  keyframes_.replace_points(0, voxel_downsample(pts.xyz, config_.keyframes.voxel_m));
  first_raw_.reset();
}

}  // namespace georeg::odometry
