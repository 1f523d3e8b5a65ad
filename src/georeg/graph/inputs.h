#pragma once
// What the pose graph consumes ([P] III-E), as plain structs so `graph` does
// not depend on odometry or georef (the pipeline converts their outputs).
//
// Frames: odom (gravity aligned, the spline T_X lives here), map (world CRS
// minus origin), body (IMU). Poses are body -> frame. Covariances of poses are
// in the RIGHT perturbation T <- T Exp(delta), delta = [rho; phi]
// (geometry/se3.h), i.e. the residual Log(T_meas^-1 T_est) is whitened with them.
#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <vector>

#include "georeg/geometry/se3.h"
#include "georeg/sensors/imu_preintegration.h"

namespace georeg::graph {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// One processed scan: its stamp and odometry pose (initial guess of T_X).
struct ScanInput {
  double stamp = 0.0;             ///< [s]
  geometry::SE3d T_odom_body;     ///< odometry pose at the stamp
};

/// d_o: scan at t_s relative to its previous keyframe at t_k: T_o ~ T_X(t_k)^-1 T_X(t_s).
/// Also used for d_r (T_rel between local maps, [P] III-E).
struct RelativeInput {
  double t_from = 0.0;  ///< t_k (or t_0) [s]
  double t_to = 0.0;    ///< t_s (or t_1) [s]
  geometry::SE3d T_rel;
  Matrix6d covariance = Matrix6d::Identity();  ///< right perturbation of T_rel, [rho; phi]
};

/// e_Delta: preintegrated IMU from t_from to t_to (consecutive scans).
struct ImuInput {
  double t_from = 0.0;
  double t_to = 0.0;
  sensors::ImuPreintegration preintegration{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {}};
};

/// d_a: refined GNSS pose of the body in the map frame.
struct AbsolutePoseInput {
  double t = 0.0;
  geometry::SE3d T_map_body;
  Matrix6d information = Matrix6d::Identity();  ///< right perturbation of T_map_body, [rho; phi]
  std::size_t local_map = 0;                    ///< for reports
};

/// d_a,p: raw GNSS position in the map frame.
struct AbsolutePositionInput {
  double t = 0.0;
  Eigen::Vector3d p_map = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< [m^2], map axes (east, north, up)
};

struct GraphInput {
  std::vector<ScanInput> scans;                    ///< sorted by stamp
  std::vector<RelativeInput> odometry;             ///< d_o
  std::vector<ImuInput> imu;                       ///< e_Delta
  std::vector<AbsolutePoseInput> refined;          ///< d_a
  std::vector<AbsolutePositionInput> gnss;         ///< d_a,p
  std::vector<RelativeInput> relative;             ///< d_r
  Eigen::Vector3d gyro_bias0 = Eigen::Vector3d::Zero();   ///< initial biases [rad/s]
  Eigen::Vector3d accel_bias0 = Eigen::Vector3d::Zero();  ///< [m/s^2]
  std::optional<geometry::SE3d> T_a_initial;  ///< anchor guess (else from the alignment)
};

/// The refined pose of a local map, T_ref = T_map_local (local = odom frame),
/// as a body pose at the local map's reference time for d_a:
///   T_map_body = T_ref T_odom_body.
/// With T_ref <- T_ref Exp(delta): T_map_body Exp(Ad(T_odom_body^-1) delta), so the
/// information becomes Ad^-T H Ad^-1 (H: registration information, right perturbation).
AbsolutePoseInput absolute_from_refinement(double t, const geometry::SE3d& T_ref,
                                           const geometry::SE3d& T_odom_body,
                                           const Matrix6d& registration_information);

}  // namespace georeg::graph
