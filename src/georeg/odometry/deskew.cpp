#include "georeg/odometry/deskew.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "georeg/common/error.h"

namespace georeg::odometry {

Eigen::Isometry3d ScanMotion::at(double time) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (t.empty()) return T;
  if (time <= t.front() || t.size() == 1) {
    T.linear() = q_b0_b.front().toRotationMatrix();
    T.translation() = p_b0_b.front();
    return T;
  }
  if (time >= t.back()) {
    T.linear() = q_b0_b.back().toRotationMatrix();
    T.translation() = p_b0_b.back();
    return T;
  }
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  const auto k1 = static_cast<std::size_t>(it - t.begin());
  const std::size_t k0 = k1 - 1;
  const double s = (time - t[k0]) / (t[k1] - t[k0]);
  T.linear() = q_b0_b[k0].slerp(s, q_b0_b[k1]).toRotationMatrix();
  T.translation() = (1.0 - s) * p_b0_b[k0] + s * p_b0_b[k1];
  return T;
}

ScanMotion ScanMotion::identity(double t0) {
  ScanMotion m;
  m.t = {t0};
  m.q_b0_b = {Eigen::Quaterniond::Identity()};
  m.p_b0_b = {Eigen::Vector3d::Zero()};
  return m;
}

ScanMotion imu_scan_motion(const std::vector<sensors::ImuSample>& imu, double t0, double t1,
                           const Eigen::Vector3d& v_b0, const Eigen::Vector3d& g_b0,
                           const Eigen::Vector3d& bg, const Eigen::Vector3d& ba,
                           const sensors::PreintegrationOptions& options) {
  auto window = [&] { return "sweep [" + std::to_string(t0) + ", " + std::to_string(t1) + "] s"; };
  if (!(t1 >= t0)) throw InputError("imu", "", "deskew: empty " + window());
  if (imu.empty()) throw InputError("imu", "", "deskew: no IMU samples for " + window());
  if (imu.front().t > t0 || imu.back().t < t1)
    throw InputError("imu", "", "deskew: " + window() + " not covered by the IMU samples [" +
                                    std::to_string(imu.front().t) + ", " + std::to_string(imu.back().t) + "] s");
  ScanMotion m = ScanMotion::identity(t0);
  if (t1 == t0) return m;
  // Last sample at or before t0; each sample holds until the next (as sensors::preintegrate).
  auto it = std::upper_bound(imu.begin(), imu.end(), t0,
                             [](double t, const sensors::ImuSample& s) { return t < s.t; });
  std::size_t k = static_cast<std::size_t>(it - imu.begin()) - 1;
  sensors::ImuPreintegration pre(bg, ba, sensors::ImuNoise{});
  double t = t0;
  while (t < t1) {
    const bool has_next = k + 1 < imu.size();
    if (has_next && imu[k + 1].t - imu[k].t > options.max_gap_s)
      throw InputError("imu", "t=" + std::to_string(imu[k].t) + " s",
                       "deskew: gap of " + std::to_string(imu[k + 1].t - imu[k].t) +
                           " s between IMU samples exceeds max_gap_s = " + std::to_string(options.max_gap_s) + " s");
    if (!imu[k].gyro.allFinite() || !imu[k].accel.allFinite())
      throw InputError("imu", "t=" + std::to_string(imu[k].t) + " s", "deskew: non-finite IMU sample");
    const double t_next = has_next ? std::min(imu[k + 1].t, t1) : t1;
    const double dt = t_next - t;
    if (dt > 0.0) {
      pre.integrate(dt, imu[k].gyro, imu[k].accel);
      const double s = t_next - t0;
      m.t.push_back(t_next);
      m.q_b0_b.push_back(pre.dR());
      m.p_b0_b.push_back(v_b0 * s + 0.5 * g_b0 * s * s + pre.dp());
    }
    t = t_next;
    ++k;
  }
  return m;
}

ScanMotion interpolated_motion(const Eigen::Isometry3d& T_w_b0, double t0, const Eigen::Isometry3d& T_w_b1,
                               double t1, double t_end) {
  ScanMotion m = ScanMotion::identity(t0);
  if (!(t1 > t0)) return m;
  const Eigen::Isometry3d T01 = T_w_b0.inverse() * T_w_b1;
  const Eigen::Quaterniond q01(T01.linear());
  const double s_end = std::max(1.0, (t_end - t0) / (t1 - t0));
  // Slerp beyond s = 1 is not defined: extrapolate the rotation through the axis-angle.
  const Eigen::AngleAxisd aa(q01);
  m.t.push_back(t0 + s_end * (t1 - t0));
  m.q_b0_b.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(aa.angle() * s_end, aa.axis())));
  m.p_b0_b.push_back(T01.translation() * s_end);
  return m;
}

sensors::PointCloud deskew(const sensors::PointCloud& in, const Eigen::Isometry3d& T_body_lidar,
                           const ScanMotion& motion, DeskewStats* stats) {
  sensors::PointCloud out = in;
  DeskewStats st;
  st.points = in.size();
  st.has_time = in.has_time();
  if (!in.has_time() || motion.t.size() <= 1) {
    const Eigen::Matrix3f R = T_body_lidar.linear().cast<float>();
    const Eigen::Vector3f tr = T_body_lidar.translation().cast<float>();
    for (auto& p : out.xyz) p = R * p + tr;
  } else {
    // Points of a spinning LiDAR come column by column: many share one time,
    // so the interpolated transform is cached per distinct time value.
    const double t0 = motion.t0(), t_end = motion.t_end();
    float last_time = std::numeric_limits<float>::quiet_NaN();
    bool last_outside = false;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d tr = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < in.size(); ++i) {
      const float ti = in.time_s[i];
      if (!(ti == last_time)) {  // a new time (NaN never equals: always recomputed)
        const double t = t0 + static_cast<double>(ti);
        last_outside = !(t >= t0 && t <= t_end);
        const Eigen::Isometry3d T = motion.at(std::isfinite(t) ? t : t0) * T_body_lidar;
        R = T.linear();
        tr = T.translation();
        last_time = ti;
      }
      if (last_outside) ++st.time_outside;
      out.xyz[i] = (R * in.xyz[i].cast<double>() + tr).cast<float>();
    }
  }
  if (stats) *stats = st;
  return out;
}

}  // namespace georeg::odometry
