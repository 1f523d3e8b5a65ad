#include "georeg/graph/odometry_input.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>

#include "georeg/common/error.h"
#include "georeg/io/csv.h"

namespace georeg::graph {
namespace {

/// Largest accepted | |q| - 1 | of T_o (the writer stores full precision).
constexpr double kMaxQuaternionNormError = 1e-6;
/// Relative tolerance on negative covariance eigenvalues (rounding of the CSV text).
constexpr double kPsdTolerance = 1e-9;
/// Stamps of odometry.tum and odometry_scans.csv match within this [s].
constexpr double kStampMatch = 1e-6;

}  // namespace

std::vector<OdometryScanRow> read_odometry_scans(const std::string& path) {
  io::CsvReader r(path);
  const std::size_t c_stamp = r.column("stamp"), c_has = r.column("has_T_o"), c_ref = r.column("ref_stamp");
  std::size_t c_pose[7];
  const char* pose_names[7] = {"T_o_x", "T_o_y", "T_o_z", "T_o_qx", "T_o_qy", "T_o_qz", "T_o_qw"};
  for (int i = 0; i < 7; ++i) c_pose[i] = r.column(pose_names[i]);
  std::size_t c_cov[6][6];
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j) c_cov[i][j] = c_cov[j][i] = r.column("cov_" + std::to_string(i) + std::to_string(j));
  const std::size_t c_bg[3] = {r.column("bgx"), r.column("bgy"), r.column("bgz")};

  std::vector<OdometryScanRow> rows;
  while (r.next()) {
    OdometryScanRow row;
    row.stamp = r.get_finite(c_stamp);
    if (!rows.empty() && !(row.stamp > rows.back().stamp))
      r.fail(c_stamp, "expected strictly increasing stamps, got " + std::to_string(row.stamp) + " after " +
                          std::to_string(rows.back().stamp));
    row.has_T_o = r.get_int(c_has, 0, 1) == 1;
    for (int k = 0; k < 3; ++k) row.gyro_bias[k] = r.get_finite(c_bg[k]);
    if (row.has_T_o) {
      row.ref_stamp = r.get_finite(c_ref);
      if (!(row.ref_stamp < row.stamp))
        r.fail(c_ref, "expected the keyframe stamp t_k before the scan stamp " + std::to_string(row.stamp));
      double v[7];
      for (int i = 0; i < 7; ++i) v[i] = r.get_finite(c_pose[i]);
      const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      if (std::abs(q.norm() - 1.0) > kMaxQuaternionNormError)
        r.fail(c_pose[6], "expected a unit quaternion T_o_q, norm " + std::to_string(q.norm()));
      row.T_o = geometry::SE3d(q.normalized(), Eigen::Vector3d(v[0], v[1], v[2]));
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) row.covariance(i, j) = r.get_finite(c_cov[i][j]);
      const Eigen::SelfAdjointEigenSolver<Matrix6d> es(row.covariance);
      const double lmax = es.eigenvalues().maxCoeff();
      if (!(lmax > 0.0) || es.eigenvalues().minCoeff() < -kPsdTolerance * lmax)
        r.fail(c_cov[0][0], "expected a positive semi-definite covariance of T_o with a positive eigenvalue");
    }
    rows.push_back(row);
  }
  return rows;
}

OdometryInputStats odometry_to_graph_input(const sensors::Trajectory& trajectory,
                                           const std::vector<OdometryScanRow>& rows,
                                           const std::vector<sensors::ImuSample>& imu,
                                           const sensors::ImuNoise& noise, const OdometryInputConfig& config,
                                           GraphInput& input, const std::string& source) {
  OdometryInputStats st;
  if (rows.size() != trajectory.size())
    throw InputError(source, "",
                     "expected one row per pose of odometry.tum (" + std::to_string(trajectory.size()) + "), got " +
                         std::to_string(rows.size()) + " (files from different odometry runs?)");
  Eigen::Vector3d bg_sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (std::abs(rows[i].stamp - trajectory[i].t) > kStampMatch)
      throw InputError(source, InputError::line(i + 2),
                       "expected stamp " + std::to_string(trajectory[i].t) + " of odometry.tum, got " +
                           std::to_string(rows[i].stamp));
    input.scans.push_back({trajectory[i].t, geometry::SE3d(trajectory[i].q.normalized(), trajectory[i].p)});
    bg_sum += rows[i].gyro_bias;
    if (rows[i].has_T_o) {
      // [P] III-E d_o: scan t_s to its previous keyframe t_k.
      input.odometry.push_back({rows[i].ref_stamp, rows[i].stamp, rows[i].T_o, rows[i].covariance});
    }
  }
  st.scans = input.scans.size();
  st.odometry = input.odometry.size();
  if (rows.empty()) return st;
  input.gyro_bias0 = bg_sum / static_cast<double>(rows.size());
  input.accel_bias0 = Eigen::Vector3d::Zero();
  if (!config.imu || imu.empty()) return st;  // the caller warns (OdometryInputStats::imu == 0)
  sensors::PreintegrationOptions po;
  po.max_gap_s = config.max_imu_gap_s;
  for (std::size_t i = 1; i < input.scans.size(); ++i) {
    const double t0 = input.scans[i - 1].stamp, t1 = input.scans[i].stamp;
    if (t1 - t0 > config.max_scan_gap_s || t0 < imu.front().t || t1 > imu.back().t) {
      ++st.imu_skipped;
      continue;
    }
    try {
      ImuInput m;
      m.t_from = t0;
      m.t_to = t1;
      m.preintegration = sensors::preintegrate(imu, t0, t1, input.gyro_bias0, input.accel_bias0, noise, po);
      input.imu.push_back(std::move(m));
    } catch (const InputError&) {
      ++st.imu_skipped;  // gap in imu.csv inside the window
    }
  }
  st.imu = input.imu.size();
  if (st.imu_skipped > 0)
    st.warnings.push_back(std::to_string(st.imu_skipped) + " of " + std::to_string(input.scans.size() - 1) +
                          " scan intervals have no e_Delta (IMU gap or outside imu.csv)");
  return st;
}

}  // namespace georeg::graph
