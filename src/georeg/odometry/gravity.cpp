#include "georeg/odometry/gravity.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "georeg/common/error.h"

namespace georeg::odometry {

double heading(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

Eigen::Quaterniond remove_yaw(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond undo(Eigen::AngleAxisd(-heading(q), Eigen::Vector3d::UnitZ()));
  return (undo * q).normalized();
}

namespace {

Eigen::Quaterniond attitude_at(const std::vector<sensors::AttitudeSample>& att, double t) {
  if (t <= att.front().t) return att.front().q_enu_body;
  if (t >= att.back().t) return att.back().q_enu_body;
  const auto it = std::upper_bound(att.begin(), att.end(), t,
                                   [](double x, const sensors::AttitudeSample& s) { return x < s.t; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  return a.q_enu_body.slerp((t - a.t) / (b.t - a.t), b.q_enu_body);
}

}  // namespace

Eigen::Quaterniond initial_attitude(const std::vector<sensors::ImuSample>& imu, double t0,
                                    const GravityInitConfig& cfg,
                                    const std::vector<sensors::AttitudeSample>* attitude) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  auto it = std::lower_bound(imu.begin(), imu.end(), t0,
                             [](const sensors::ImuSample& s, double t) { return s.t < t; });
  for (; it != imu.end() && it->t <= t0 + cfg.window_s; ++it) {
    if (!it->accel.allFinite()) continue;
    sum += it->accel;
    ++n;
  }
  if (n == 0)
    throw InputError("imu", "t=" + std::to_string(t0) + " s",
                     "no accelerometer sample within " + std::to_string(cfg.window_s) +
                         " s after the first scan: cannot align the odom frame with gravity");
  const Eigen::Vector3d f = sum / static_cast<double>(n);
  if (std::abs(f.norm() - cfg.gravity_mps2) > cfg.max_norm_deviation)
    throw InputError("imu", "t=" + std::to_string(t0) + " s",
                     "mean specific force " + std::to_string(f.norm()) + " m/s^2 over the first " +
                         std::to_string(cfg.window_s) + " s differs from g = " + std::to_string(cfg.gravity_mps2) +
                         " by more than " + std::to_string(cfg.max_norm_deviation) +
                         " m/s^2: expected the accelerometer in m/s^2 and the UAV not accelerating hard");
  // R f̂ = ẑ (the specific force points up in a gravity-aligned frame), then yaw 0.
  Eigen::Quaterniond q = remove_yaw(Eigen::Quaterniond::FromTwoVectors(f.normalized(), Eigen::Vector3d::UnitZ()));
  if (cfg.yaw == InitialYaw::kAttitude) {
    if (!attitude || attitude->empty())
      throw InputError("attitude", "", "odometry init.yaw = attitude, but the dataset has no attitude samples");
    const double yaw = heading(attitude_at(*attitude, t0));
    q = (Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) * q).normalized();
  }
  return q;
}

}  // namespace georeg::odometry
