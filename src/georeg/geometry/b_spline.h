#pragma once
// Uniform cumulative cubic B-spline for poses in the split representation
// SO(3) x R^3 (Sommer et al. CVPR'20, Basalt), as used by the pose graph
// T_X(t) ([P] III-E) and the simulator.
//
// Why split SO(3) x R^3 and not SE(3): the rotation is a cumulative SO(3)
// spline and the position an ordinary cubic B-spline in R^3. The world-frame
// linear velocity and acceleration are then plain polynomial derivatives of
// the position spline (sum of basis derivatives times knot positions),
// independent of the rotation knots; the IMU residual (a_W = R (a_meas - b_a)
// + g) and the simulator (IMU from the true trajectory's derivatives) need
// exactly these. On SE(3) the position would couple to the rotation
// (J_l(phi) rho) and its second derivative would need the full SE(3)
// machinery.
//
// Time representation: double seconds. The spline has a start time t0 [s]
// (absolute, on the dataset clock) and a knot spacing dt [s]. For a time t,
// i = floor((t - t0) / dt) is the segment and u = (t - t0)/dt - i in [0, 1)
// the normalised time in it; knots i, i+1, i+2, i+3 are active ("first
// active knot" = i). With N knots the valid range is [t0, t0 + (N-3) dt]
// (the end is included, evaluated as u = 1 of the last segment). A knot k
// lies "near" time t0 + (k-1) dt: the spline does not interpolate knots.
//
// Evaluation:
//   R(t) = R_i  prod_{j=1..3} Exp(B~_j(u) d_j),  d_j = Log(R_{i+j-1}^-1 R_{i+j})
//   p(t) = sum_{j=0..3} B_j(u) p_{i+j}
// with the cumulative basis B~ = M~ [1 u u^2 u^3]^T,
//   M~ = 1/6 [[6 0 0 0], [5 3 -3 1], [1 3 3 -2], [0 0 0 1]]
// and the ordinary basis B_j = B~_j - B~_{j+1}.
//
// Knot storage: each knot is 7 doubles [qx qy qz qw x y z] (Eigen quaternion
// coefficient order, then position), knots contiguous in one array, so a
// knot can be a Ceres parameter block in place (knot_data(k)) with a
// quaternion manifold on its first 4 entries (e.g. ceres::EigenQuaternionManifold
// x ceres::EuclideanManifold<3> via ceres::ProductManifold).
//
// Jacobians with respect to knots: rotation knots are perturbed on the right,
// R_k <- R_k Exp(delta_k), delta_k in R^3; positions additively, p_k <- p_k + dp_k.
// The evaluated rotation is likewise perturbed on the right,
// R(t) <- R(t) Exp(eps). Angular velocity depends on the rotation knots only,
// velocity/acceleration on the position knots only, so their Jacobians are
// separate blocks (position blocks are scalar multiples of I).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "georeg/geometry/se3.h"
#include "georeg/geometry/so3.h"

namespace georeg::geometry {

inline constexpr int kSplineOrder = 4;     ///< cubic: 4 active knots
inline constexpr int kKnotSize = 7;        ///< doubles per knot [qx qy qz qw x y z]

/// Where a time falls on the spline.
struct SplineSegment {
  std::size_t first_knot = 0;  ///< i: knots i..i+3 are active
  double u = 0.0;              ///< normalised time in [0, 1]
};

/// d R(t) / d delta_{first_knot + j}, right perturbations (3x3 each).
struct RotationJacobian {
  std::size_t first_knot = 0;
  std::array<Eigen::Matrix3d, kSplineOrder> d_rot{};
};

/// d value / d p_{first_knot + j} = weight[j] * I (3x3).
struct PositionJacobian {
  std::size_t first_knot = 0;
  std::array<double, kSplineOrder> weight{};
};

/// Jacobian of pose(t) = (R(t), p(t)) in the split perturbation
/// R(t) <- R(t) Exp(eps), p(t) <- p(t) + dp: rotation block per knot rotation
/// and scalar position weight per knot position (no cross terms).
struct PoseJacobian {
  RotationJacobian rotation;
  PositionJacobian position;
};

/// Cubic B-spline basis values at u.
struct SplineBasis {
  /// Cumulative basis B~_j(u), j = 0..3 (B~_0 = 1), and its first and second
  /// derivatives with respect to u.
  std::array<double, kSplineOrder> cumulative{}, d_cumulative{}, dd_cumulative{};
  /// Ordinary basis B_j(u) and derivatives with respect to u.
  std::array<double, kSplineOrder> value{}, d_value{}, dd_value{};
};
SplineBasis spline_basis(double u);

/// The uniform cumulative cubic B-spline T_X(t).
class CubicBSpline {
 public:
  CubicBSpline() = default;
  /// Throws std::invalid_argument when dt <= 0, t0 or dt non-finite, or fewer
  /// than 4 knots. Quaternions are normalised.
  CubicBSpline(double t0, double dt, const std::vector<SE3d>& knots);

  double t0() const { return t0_; }
  double dt() const { return dt_; }
  std::size_t num_knots() const { return data_.size() / kKnotSize; }
  /// Valid time range [t_min, t_max] = [t0, t0 + (N-3) dt].
  double t_min() const { return t0_; }
  double t_max() const;
  bool contains(double t) const { return num_knots() >= 4 && t >= t_min() && t <= t_max(); }

  /// Segment index and u; throws std::out_of_range when !contains(t).
  SplineSegment segment(double t) const;

  SE3d knot(std::size_t k) const;
  void set_knot(std::size_t k, const SE3d& value);
  /// Raw knot storage [qx qy qz qw x y z] (e.g. for a Ceres parameter block).
  double* knot_data(std::size_t k) { return data_.data() + kKnotSize * k; }
  const double* knot_data(std::size_t k) const { return data_.data() + kKnotSize * k; }

  /// Pose T_X(t) (body -> odom): R(t), p(t).
  SE3d pose(double t, PoseJacobian* J = nullptr) const;
  Eigen::Quaterniond rotation(double t, RotationJacobian* J = nullptr) const;
  Eigen::Vector3d position(double t, PositionJacobian* J = nullptr) const;
  /// Angular velocity in the body frame, omega = vee(R^T dR/dt) [rad/s].
  Eigen::Vector3d angular_velocity_body(double t, RotationJacobian* J = nullptr) const;
  /// Linear velocity dp/dt in the world (spline) frame [m/s].
  Eigen::Vector3d linear_velocity_world(double t, PositionJacobian* J = nullptr) const;
  /// Linear acceleration d^2p/dt^2 in the world (spline) frame [m/s^2], no gravity.
  Eigen::Vector3d linear_acceleration_world(double t, PositionJacobian* J = nullptr) const;

 private:
  double t0_ = 0.0, dt_ = 1.0;
  std::vector<double> data_;  // kKnotSize doubles per knot
};

// ---------------------------------------------------------------------------
// Templated evaluation from 4 raw knots (for Ceres AutoDiff cost functors).
// knots[j] points to knot first_knot + j in the layout [qx qy qz qw x y z];
// u in [0, 1] (pass T(u) for a constant time), dt the knot spacing [s].
// Results equal CubicBSpline's for the same knots.
// ---------------------------------------------------------------------------

namespace detail {
template <class T>
void cumulative_basis(const T& u, T b[4], T db[4], T ddb[4]) {
  const T u2 = u * u, u3 = u2 * u;
  // M~ = 1/6 [[6 0 0 0], [5 3 -3 1], [1 3 3 -2], [0 0 0 1]]
  b[0] = T(1);
  b[1] = (T(5) + T(3) * u - T(3) * u2 + u3) / T(6);
  b[2] = (T(1) + T(3) * u + T(3) * u2 - T(2) * u3) / T(6);
  b[3] = u3 / T(6);
  db[0] = T(0);
  db[1] = (T(3) - T(6) * u + T(3) * u2) / T(6);
  db[2] = (T(3) + T(6) * u - T(6) * u2) / T(6);
  db[3] = T(3) * u2 / T(6);
  ddb[0] = T(0);
  ddb[1] = (-T(6) + T(6) * u) / T(6);
  ddb[2] = (T(6) - T(12) * u) / T(6);
  ddb[3] = T(6) * u / T(6);
}
template <class T>
Eigen::Quaternion<T> knot_rotation(const T* k) {
  return Eigen::Quaternion<T>(k[3], k[0], k[1], k[2]);
}
template <class T>
Vec3<T> knot_position(const T* k) {
  return Vec3<T>(k[4], k[5], k[6]);
}
}  // namespace detail

/// Rotation R(t) from 4 raw knots.
template <class T>
Eigen::Quaternion<T> spline_rotation(const T* const knots[4], const T& u) {
  T b[4], db[4], ddb[4];
  detail::cumulative_basis(u, b, db, ddb);
  Eigen::Quaternion<T> q = detail::knot_rotation(knots[0]);
  for (int j = 1; j < 4; ++j) {
    const Eigen::Quaternion<T> qa = detail::knot_rotation(knots[j - 1]);
    const Eigen::Quaternion<T> qb = detail::knot_rotation(knots[j]);
    const Vec3<T> d = so3::log(Eigen::Quaternion<T>(qa.conjugate() * qb));
    q = q * so3::exp(Vec3<T>(b[j] * d));
  }
  return q;
}

/// Position p(t) from 4 raw knots.
template <class T>
Vec3<T> spline_position(const T* const knots[4], const T& u) {
  T b[4], db[4], ddb[4];
  detail::cumulative_basis(u, b, db, ddb);
  Vec3<T> p = detail::knot_position(knots[0]);
  for (int j = 1; j < 4; ++j) {
    p += b[j] * (detail::knot_position(knots[j]) - detail::knot_position(knots[j - 1]));
  }
  return p;
}

/// Pose T_X(t) = (R(t), p(t)) from 4 raw knots.
template <class T>
void spline_pose(const T* const knots[4], const T& u, Eigen::Quaternion<T>* q, Vec3<T>* p) {
  *q = spline_rotation(knots, u);
  *p = spline_position(knots, u);
}
template <class T>
SE3<T> spline_pose(const T* const knots[4], const T& u) {
  return SE3<T>(spline_rotation(knots, u), spline_position(knots, u));
}

/// Angular velocity in the body frame [rad/s] from 4 raw knots (Basalt recursion:
/// omega_{j+1} = Exp(-B~_j d_j) omega_j + dB~_j/dt d_j).
template <class T>
Vec3<T> spline_angular_velocity_body(const T* const knots[4], const T& u, double dt) {
  T b[4], db[4], ddb[4];
  detail::cumulative_basis(u, b, db, ddb);
  const T inv_dt = T(1.0 / dt);
  Vec3<T> omega = Vec3<T>::Zero();
  for (int j = 1; j < 4; ++j) {
    const Eigen::Quaternion<T> qa = detail::knot_rotation(knots[j - 1]);
    const Eigen::Quaternion<T> qb = detail::knot_rotation(knots[j]);
    const Vec3<T> d = so3::log(Eigen::Quaternion<T>(qa.conjugate() * qb));
    const Eigen::Quaternion<T> A = so3::exp(Vec3<T>(b[j] * d));
    omega = A.conjugate() * omega + (db[j] * inv_dt) * d;
  }
  return omega;
}

/// Linear velocity in the world frame [m/s] from 4 raw knots.
template <class T>
Vec3<T> spline_linear_velocity_world(const T* const knots[4], const T& u, double dt) {
  T b[4], db[4], ddb[4];
  detail::cumulative_basis(u, b, db, ddb);
  Vec3<T> v = Vec3<T>::Zero();
  for (int j = 1; j < 4; ++j) {
    v += db[j] * (detail::knot_position(knots[j]) - detail::knot_position(knots[j - 1]));
  }
  return v * T(1.0 / dt);
}

/// Linear acceleration in the world frame [m/s^2] (no gravity) from 4 raw knots.
template <class T>
Vec3<T> spline_linear_acceleration_world(const T* const knots[4], const T& u, double dt) {
  T b[4], db[4], ddb[4];
  detail::cumulative_basis(u, b, db, ddb);
  Vec3<T> a = Vec3<T>::Zero();
  for (int j = 1; j < 4; ++j) {
    a += ddb[j] * (detail::knot_position(knots[j]) - detail::knot_position(knots[j - 1]));
  }
  return a * T(1.0 / (dt * dt));
}

// ---------------------------------------------------------------------------
// Fitting a spline to timestamped pose samples.
// ---------------------------------------------------------------------------

/// One pose sample for the fit: body -> world at time t.
struct PoseSample {
  double t = 0.0;  ///< [s]
  SE3d pose;
};

struct SplineFitConfig {
  double dt_s = 0.1;                 ///< knot spacing [s] ([P] III-E default 0.1 s)
  double smoothness_weight = 1e-6;   ///< weight of squared knot second differences
                                     ///< (per knot, relative to one sample residual);
                                     ///< keeps spans without samples well posed
  int max_iterations = 20;           ///< Gauss-Newton iterations for the rotation knots
  double tolerance_rad = 1e-12;      ///< stop when the largest rotation update is below [rad]
};
template <class V>
void describe(V& v, SplineFitConfig& c) {
  v.field("dt_s", c.dt_s, "knot spacing of the fitted spline [s] ([P] III-E: 0.1 s)");
  v.field("smoothness_weight", c.smoothness_weight,
          "weight of squared second differences of knots relative to one sample residual; "
          "regularises spans without samples (raise it to smooth sparse waypoints)");
  v.field("max_iterations", c.max_iterations, "Gauss-Newton iterations for the rotation knots");
  v.field("tolerance_rad", c.tolerance_rad, "stop when the largest rotation update is below this [rad]");
}

struct SplineFitResult {
  CubicBSpline spline;
  int iterations = 0;              ///< Gauss-Newton iterations used for rotations
  double rms_rotation_rad = 0.0;   ///< RMS of |Log(R_sample^-1 R(t))| over samples
  double rms_position_m = 0.0;     ///< RMS of |p(t) - p_sample| over samples
};

/// Least-squares fit of a spline to samples (times strictly increasing, at
/// least 2 samples, finite values). t0 = first sample time; the knot count is
/// chosen so that the valid range covers the last sample. Positions are a
/// linear least-squares problem (solved exactly), rotations are refined by
/// Gauss-Newton with the spline's own Jacobians, starting from the samples
/// interpolated at the knot times. Bad input throws georeg::InputError
/// (source `source`, where "sample <k>").
SplineFitResult fit_spline(std::span<const PoseSample> samples, const SplineFitConfig& config = {},
                           const std::string& source = "spline fit");

}  // namespace georeg::geometry
