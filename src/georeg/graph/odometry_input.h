#pragma once
// The graph's odometry-side inputs from the files `georeg odometry --out OUT`
// wrote (odometry/output.h): odometry.tum (T_X initial guess at every scan
// stamp), odometry_scans.csv (d_o: T_o to the previous keyframe with its 6x6
// covariance, [P] III-E) and the dataset's imu.csv, preintegrated between
// consecutive scan stamps for e_Delta ([P] III-E, Basalt).
//
// The IMU windows are preintegrated at one linearisation point for the whole
// flight: the mean of the odometry's gyro bias estimates and a zero accel
// bias (the odometry does not estimate it); the graph's bias block starts
// there and the residual corrects to first order (bias Jacobians).
#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

#include "georeg/graph/inputs.h"
#include "georeg/sensors/imu_preintegration.h"
#include "georeg/sensors/measurements.h"

namespace georeg::graph {

/// One row of odometry_scans.csv that the graph needs.
struct OdometryScanRow {
  double stamp = 0.0;
  bool has_T_o = false;
  double ref_stamp = 0.0;          ///< t_k of the previous keyframe
  geometry::SE3d T_o;              ///< T_X(t_k)^-1 T_X(t_s)
  Matrix6d covariance = Matrix6d::Identity();  ///< [rho; phi], right perturbation
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
};

/// Reads odometry_scans.csv (InputError naming the file, line and column for a
/// missing column, a bad number, a non-unit quaternion, a non-finite or not
/// positive semi-definite covariance, stamps not strictly increasing).
std::vector<OdometryScanRow> read_odometry_scans(const std::string& path);

struct OdometryInputConfig {
  bool imu = true;                 ///< preintegrate imu.csv between consecutive scans (e_Delta)
  double max_imu_gap_s = 0.05;     ///< a larger gap between IMU samples drops that e_Delta (counted)
  double max_scan_gap_s = 1.0;     ///< no e_Delta across a larger gap between scans [s]
};
template <class V>
void describe(V& v, OdometryInputConfig& c) {
  v.field("imu", c.imu, "preintegrate imu.csv between consecutive scans for e_Delta ([P] III-E)");
  v.field("max_imu_gap_s", c.max_imu_gap_s,
          "largest gap between IMU samples inside a window; a window with a larger one gets no e_Delta [s]")
      .range(1e-4, 10.0);
  v.field("max_scan_gap_s", c.max_scan_gap_s, "no e_Delta between scans farther apart than this [s]")
      .range(1e-3, 1e6);
}

struct OdometryInputStats {
  std::size_t scans = 0;
  std::size_t odometry = 0;            ///< d_o
  std::size_t imu = 0;                 ///< e_Delta
  std::size_t imu_skipped = 0;         ///< windows not covered by imu.csv or with gaps
  std::vector<std::string> warnings;
};

/// Fills input.scans, input.odometry, input.imu and the initial biases from the
/// odometry outputs (trajectory = odometry.tum, rows = odometry_scans.csv,
/// matched by stamp) and the IMU samples. InputError when a row of
/// odometry_scans.csv has no pose in odometry.tum (source names the file).
OdometryInputStats odometry_to_graph_input(const sensors::Trajectory& trajectory,
                                           const std::vector<OdometryScanRow>& rows,
                                           const std::vector<sensors::ImuSample>& imu,
                                           const sensors::ImuNoise& noise, const OdometryInputConfig& config,
                                           GraphInput& input, const std::string& source = "odometry_scans.csv");

}  // namespace georeg::graph
