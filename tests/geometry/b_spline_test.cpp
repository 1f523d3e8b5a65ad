#include "georeg/geometry/b_spline.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "georeg/common/error.h"
#include "geometry/test_util.h"

namespace georeg::geometry {
namespace {

using test::numeric_jacobian;
using Q = Eigen::Quaterniond;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

/// A random spline with large rotation increments between knots (up to ~1 rad).
CubicBSpline random_spline(std::size_t n, double t0 = 3.7, double dt = 0.1) {
  std::vector<SE3d> knots(n);
  Q q = test::random_quat();
  V3 p = test::random_vector(5.0);
  for (auto& k : knots) {
    q = q * so3::exp(test::random_rotvec(test::uniform(0.0, 1.0)));
    p += test::random_vector(1.0);
    k = SE3d(q, p);
  }
  return CubicBSpline(t0, dt, knots);
}

/// Copy of s with knot k perturbed: R_k <- R_k Exp(d) (right), p_k <- p_k + dp.
CubicBSpline perturbed(const CubicBSpline& s, std::size_t k, const V3& d_rot, const V3& d_pos) {
  CubicBSpline out = s;
  SE3d knot = s.knot(k);
  knot.q = knot.q * so3::exp(d_rot);
  knot.t += d_pos;
  out.set_knot(k, knot);
  return out;
}

std::vector<double> random_times(const CubicBSpline& s, int n) {
  std::vector<double> t = {s.t_min(), s.t_max(), s.t_min() + 2 * s.dt()};  // ends and a knot time
  for (int i = 0; i < n; ++i) t.push_back(test::uniform(s.t_min(), s.t_max()));
  return t;
}

TEST(SplineBasis, PartitionOfUnityAndDerivatives) {
  for (double u : {0.0, 0.2, 0.5, 0.93, 1.0}) {
    const SplineBasis B = spline_basis(u);
    double sum = 0.0, dsum = 0.0, ddsum = 0.0;
    for (int j = 0; j < 4; ++j) {
      sum += B.value[j];
      dsum += B.d_value[j];
      ddsum += B.dd_value[j];
      EXPECT_GE(B.value[j], 0.0);
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
    EXPECT_NEAR(dsum, 0.0, 1e-15);
    EXPECT_NEAR(ddsum, 0.0, 1e-15);
    EXPECT_EQ(B.cumulative[0], 1.0);
    // Uniform cubic B-spline at u = 0: (1/6, 4/6, 1/6, 0).
    if (u == 0.0) {
      EXPECT_NEAR(B.value[0], 1.0 / 6, 1e-15);
      EXPECT_NEAR(B.value[1], 4.0 / 6, 1e-15);
      EXPECT_NEAR(B.value[2], 1.0 / 6, 1e-15);
    }
    // Derivatives against finite differences in u.
    const double h = 1e-6;
    const SplineBasis Bp = spline_basis(u + h), Bm = spline_basis(u - h);
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(B.d_value[j], (Bp.value[j] - Bm.value[j]) / (2 * h), 1e-8);
      EXPECT_NEAR(B.dd_value[j], (Bp.d_value[j] - Bm.d_value[j]) / (2 * h), 1e-8);
    }
  }
}

TEST(CubicBSpline, TimeRangeAndSegments) {
  const CubicBSpline s = random_spline(10, 100.0, 0.25);
  EXPECT_EQ(s.num_knots(), 10u);
  EXPECT_DOUBLE_EQ(s.t_min(), 100.0);
  EXPECT_DOUBLE_EQ(s.t_max(), 100.0 + 7 * 0.25);
  const SplineSegment a = s.segment(100.0 + 2.5 * 0.25);
  EXPECT_EQ(a.first_knot, 2u);
  EXPECT_NEAR(a.u, 0.5, 1e-12);
  const SplineSegment end = s.segment(s.t_max());
  EXPECT_EQ(end.first_knot, 6u);
  EXPECT_NEAR(end.u, 1.0, 1e-12);
  EXPECT_THROW(s.pose(s.t_max() + 1e-6), std::out_of_range);
  EXPECT_THROW(s.pose(s.t_min() - 1e-6), std::out_of_range);
  EXPECT_THROW(s.pose(std::nan("")), std::out_of_range);
  EXPECT_THROW(CubicBSpline(0.0, 0.1, std::vector<SE3d>(3)), std::invalid_argument);
  EXPECT_THROW(CubicBSpline(0.0, 0.0, std::vector<SE3d>(4)), std::invalid_argument);
  EXPECT_THROW(CubicBSpline(0.0, -0.1, std::vector<SE3d>(4)), std::invalid_argument);
  // Continuity across a segment boundary.
  const double tb = 100.0 + 3 * 0.25;
  const SE3d l = s.pose(tb - 1e-9), r = s.pose(tb + 1e-9);
  EXPECT_LT((l.t - r.t).norm(), 1e-7);
  EXPECT_LT(so3::log(Q(l.q.conjugate() * r.q)).norm(), 1e-7);
}

TEST(CubicBSpline, ConstantKnotsGiveConstantPose) {
  const SE3d X(test::random_quat(), V3(1, 2, 3));
  const CubicBSpline s(0.0, 0.1, std::vector<SE3d>(6, X));
  for (double t : {0.0, 0.13, 0.3}) {
    EXPECT_LT((s.pose(t).matrix() - X.matrix()).norm(), 1e-14);
    EXPECT_LT(s.angular_velocity_body(t).norm(), 1e-14);
    EXPECT_LT(s.linear_velocity_world(t).norm(), 1e-13);
  }
}

TEST(CubicBSpline, RotationAndPositionJacobiansMatchFiniteDifferences) {
  const CubicBSpline s = random_spline(12);
  for (double t : random_times(s, 8)) {
    PoseJacobian J;
    const SE3d T = s.pose(t, &J);
    for (int j = 0; j < 4; ++j) {
      const std::size_t k = J.rotation.first_knot + j;
      const M3 num_rot = numeric_jacobian<3, 3>([&](const V3& d) {
        return V3(so3::log(Q(T.q.conjugate() * perturbed(s, k, d, V3::Zero()).rotation(t))));
      });
      EXPECT_LT((J.rotation.d_rot[j] - num_rot).norm(), 1e-7) << "t " << t << " knot " << j;
      const M3 num_pos = numeric_jacobian<3, 3>([&](const V3& d) {
        return V3(perturbed(s, k, V3::Zero(), d).position(t));
      });
      EXPECT_LT((J.position.weight[j] * M3::Identity() - num_pos).norm(), 1e-8) << "t " << t;
      // Rotation knots do not move the position and vice versa (split representation).
      EXPECT_LT((perturbed(s, k, V3(0.1, 0.2, 0.3), V3::Zero()).position(t) - T.t).norm(), 1e-14);
    }
    EXPECT_EQ(J.rotation.first_knot, J.position.first_knot);
    EXPECT_EQ(J.rotation.first_knot, s.segment(t).first_knot);
  }
}

TEST(CubicBSpline, AngularVelocityJacobianMatchesFiniteDifferences) {
  const CubicBSpline s = random_spline(12);
  for (double t : random_times(s, 8)) {
    RotationJacobian J;
    const V3 w = s.angular_velocity_body(t, &J);
    for (int j = 0; j < 4; ++j) {
      const std::size_t k = J.first_knot + j;
      const M3 num = numeric_jacobian<3, 3>([&](const V3& d) {
        return V3(perturbed(s, k, d, V3::Zero()).angular_velocity_body(t) - w);
      });
      EXPECT_LT((J.d_rot[j] - num).norm(), 1e-6 * std::max(1.0, num.norm())) << "t " << t << " knot " << j;
    }
  }
}

TEST(CubicBSpline, VelocityAndAccelerationJacobiansMatchFiniteDifferences) {
  const CubicBSpline s = random_spline(12);
  for (double t : random_times(s, 8)) {
    PositionJacobian Jv, Ja;
    s.linear_velocity_world(t, &Jv);
    s.linear_acceleration_world(t, &Ja);
    for (int j = 0; j < 4; ++j) {
      const std::size_t k = Jv.first_knot + j;
      const M3 nv = numeric_jacobian<3, 3>([&](const V3& d) { return V3(perturbed(s, k, V3::Zero(), d).linear_velocity_world(t)); });
      const M3 na = numeric_jacobian<3, 3>([&](const V3& d) { return V3(perturbed(s, k, V3::Zero(), d).linear_acceleration_world(t)); });
      EXPECT_LT((Jv.weight[j] * M3::Identity() - nv).norm(), 1e-6);
      EXPECT_LT((Ja.weight[j] * M3::Identity() - na).norm(), 1e-4);
    }
  }
}

TEST(CubicBSpline, DerivativesInTimeMatchFiniteDifferences) {
  const CubicBSpline s = random_spline(12);
  const double h = 1e-5;
  for (int i = 0; i < 10; ++i) {
    const double t = test::uniform(s.t_min() + h, s.t_max() - h);
    const Q q = s.rotation(t);
    // omega_body = vee(R^T dR/dt)
    const V3 w_num = (so3::log(Q(q.conjugate() * s.rotation(t + h))) - so3::log(Q(q.conjugate() * s.rotation(t - h)))) / (2 * h);
    EXPECT_LT((s.angular_velocity_body(t) - w_num).norm(), 1e-5 * std::max(1.0, w_num.norm())) << t;
    const V3 v_num = (s.position(t + h) - s.position(t - h)) / (2 * h);
    EXPECT_LT((s.linear_velocity_world(t) - v_num).norm(), 1e-5 * std::max(1.0, v_num.norm()));
    const V3 a_num = (s.linear_velocity_world(t + h) - s.linear_velocity_world(t - h)) / (2 * h);
    EXPECT_LT((s.linear_acceleration_world(t) - a_num).norm(), 1e-5 * std::max(1.0, a_num.norm()));
  }
}

/// Raw knot pointers of the segment of t.
struct RawKnots {
  const double* k[4];
  double u;
};
RawKnots raw_knots(const CubicBSpline& s, double t) {
  const SplineSegment seg = s.segment(t);
  RawKnots r;
  for (int j = 0; j < 4; ++j) r.k[j] = s.knot_data(seg.first_knot + j);
  r.u = seg.u;
  return r;
}

TEST(SplineTemplated, EqualsClassEvaluation) {
  const CubicBSpline s = random_spline(9, -2.0, 0.05);
  for (double t : random_times(s, 10)) {
    const RawKnots r = raw_knots(s, t);
    Q q;
    V3 p;
    spline_pose(r.k, r.u, &q, &p);
    const SE3d T = s.pose(t);
    EXPECT_LT(so3::log(Q(q.conjugate() * T.q)).norm(), 1e-13);
    EXPECT_LT((p - T.t).norm(), 1e-12);
    EXPECT_LT((spline_angular_velocity_body(r.k, r.u, s.dt()) - s.angular_velocity_body(t)).norm(), 1e-11);
    EXPECT_LT((spline_linear_velocity_world(r.k, r.u, s.dt()) - s.linear_velocity_world(t)).norm(), 1e-10);
    EXPECT_LT((spline_linear_acceleration_world(r.k, r.u, s.dt()) - s.linear_acceleration_world(t)).norm(), 1e-8);
  }
}

// Jets through the templated evaluation reproduce the analytic Jacobians: the
// rotation knots get a Jet increment R_k Exp(delta), delta = 0 with unit derivatives.
TEST(SplineTemplated, JetDerivativesEqualAnalyticJacobians) {
  using J = ceres::Jet<double, 6>;
  const CubicBSpline s = random_spline(8);
  for (double t : random_times(s, 5)) {
    const RawKnots r = raw_knots(s, t);
    RotationJacobian Jrot, Jw;
    PositionJacobian Jacc;
    const Q q_ref = s.rotation(t, &Jrot);
    s.angular_velocity_body(t, &Jw);
    s.linear_acceleration_world(t, &Jacc);
    for (int m = 0; m < 4; ++m) {
      J data[4][7];
      for (int j = 0; j < 4; ++j) {
        for (int c = 0; c < 7; ++c) data[j][c] = J(r.k[j][c]);
        if (j == m) {
          Vec3<J> delta(J(0.0, 0), J(0.0, 1), J(0.0, 2));
          const Eigen::Quaternion<J> qk = detail::knot_rotation(data[j]) * so3::exp(delta);
          data[j][0] = qk.x(); data[j][1] = qk.y(); data[j][2] = qk.z(); data[j][3] = qk.w();
          for (int c = 0; c < 3; ++c) data[j][4 + c] += J(0.0, 3 + c);
        }
      }
      const J* const knots[4] = {data[0], data[1], data[2], data[3]};
      const Eigen::Quaternion<J> qj = spline_rotation(knots, J(r.u));
      const Vec3<J> eps = so3::log(Eigen::Quaternion<J>(q_ref.cast<J>().conjugate() * qj));
      const Vec3<J> w = spline_angular_velocity_body(knots, J(r.u), s.dt());
      const Vec3<J> a = spline_linear_acceleration_world(knots, J(r.u), s.dt());
      for (int row = 0; row < 3; ++row) {
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(eps[row].v[c], Jrot.d_rot[m](row, c), 1e-10);
          EXPECT_NEAR(w[row].v[c], Jw.d_rot[m](row, c), 1e-9);
          EXPECT_NEAR(a[row].v[3 + c], row == c ? Jacc.weight[m] : 0.0, 1e-9);
          EXPECT_NEAR(a[row].v[c], 0.0, 1e-12);  // acceleration ignores rotations
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Fit to an analytic helix with changing yaw.
// ---------------------------------------------------------------------------

struct Helix {
  double radius = 20.0, omega = 0.25, climb = 0.5;  // [m], [rad/s], [m/s]
  V3 position(double t) const { return V3(radius * std::cos(omega * t), radius * std::sin(omega * t), climb * t); }
  V3 acceleration(double t) const {
    return V3(-radius * omega * omega * std::cos(omega * t), -radius * omega * omega * std::sin(omega * t), 0.0);
  }
  /// Yaw with a varying rate plus small roll/pitch oscillations.
  Q rotation(double t) const {
    const double yaw = omega * t + M_PI / 2 + 0.4 * std::sin(0.5 * t);
    const double pitch = 0.05 * std::sin(0.7 * t), roll = 0.08 * std::cos(0.3 * t);
    return Q(Eigen::AngleAxisd(yaw, V3::UnitZ()) * Eigen::AngleAxisd(pitch, V3::UnitY()) *
             Eigen::AngleAxisd(roll, V3::UnitX()));
  }
  V3 angular_velocity_body(double t) const {  // central differences of the analytic rotation
    const double h = 1e-5;
    return (so3::log(Q(rotation(t).conjugate() * rotation(t + h))) -
            so3::log(Q(rotation(t).conjugate() * rotation(t - h)))) / (2 * h);
  }
};

TEST(SplineFit, ReproducesHelixWithChangingYaw) {
  // 30 s at 200 Hz, knots every dt = 0.1 s ([P] III-E default).
  const Helix h;
  std::vector<PoseSample> samples;
  for (int i = 0; i <= 6000; ++i) {
    const double t = 1000.0 + i * 0.005;
    samples.push_back({t, SE3d(h.rotation(t - 1000.0), h.position(t - 1000.0))});
  }
  SplineFitConfig cfg;
  cfg.dt_s = 0.1;
  const SplineFitResult fit = fit_spline(samples, cfg);
  const CubicBSpline& s = fit.spline;
  EXPECT_DOUBLE_EQ(s.t_min(), 1000.0);
  EXPECT_GE(s.t_max(), samples.back().t);
  EXPECT_EQ(s.num_knots(), 303u);
  EXPECT_LT(fit.rms_position_m, 1e-4);
  EXPECT_LT(fit.rms_rotation_rad, 1e-5);

  double max_pos = 0, max_rot = 0, max_acc_rel = 0, max_w = 0;
  const double acc_mag = h.radius * h.omega * h.omega;  // 1.25 m/s^2
  // Times between knots, over the whole range.
  for (std::size_t k = 0; k + 1 < s.num_knots() - 3; ++k) {
    for (double frac : {0.17, 0.5, 0.83}) {
      const double t = s.t0() + (k + frac) * s.dt();
      const double ta = t - 1000.0;
      const SE3d T = s.pose(t);
      max_pos = std::max(max_pos, (T.t - h.position(ta)).norm());
      max_rot = std::max(max_rot, so3::log(Q(h.rotation(ta).conjugate() * T.q)).norm());
      max_acc_rel = std::max(max_acc_rel, (s.linear_acceleration_world(t) - h.acceleration(ta)).norm() / acc_mag);
      max_w = std::max(max_w, (s.angular_velocity_body(t) - h.angular_velocity_body(ta)).norm());
    }
  }
  EXPECT_LT(max_pos, 1e-3);                      // 1 mm
  EXPECT_LT(max_rot, 0.01 * M_PI / 180.0);       // 0.01 deg
  EXPECT_LT(max_acc_rel, 0.01);                  // 1 % of |a|
  EXPECT_LT(max_w, 1e-3);                        // rad/s
  std::ostringstream os;
  os << "max pos " << max_pos << " m, rot " << max_rot << " rad, acc " << max_acc_rel << " rel, omega " << max_w
     << " rad/s";
  RecordProperty("errors", os.str());
}

TEST(SplineFit, BridgesGapsWithSmoothness) {
  // Samples with a 1 s gap (10 knot spans without data): positions on a line.
  std::vector<PoseSample> samples;
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.02;
    if (t > 0.5 && t < 1.5) continue;
    samples.push_back({t, SE3d(so3::exp(V3(0, 0, 0.3 * t)), V3(2.0 * t, -t, 0.5))});
  }
  const SplineFitResult fit = fit_spline(samples);
  // Linear motion is in the null space of the second-difference penalty: still exact.
  EXPECT_LT((fit.spline.position(1.0) - V3(2.0, -1.0, 0.5)).norm(), 1e-4);
  EXPECT_LT(so3::log(Q(so3::exp(V3(0, 0, 0.3)).conjugate() * fit.spline.rotation(1.0))).norm(), 1e-4);
  SplineFitConfig no_smooth;
  no_smooth.smoothness_weight = 0.0;
  EXPECT_THROW(fit_spline(samples, no_smooth), InputError);
}

TEST(SplineFit, RejectsBadSamples) {
  std::vector<PoseSample> ok = {{0.0, SE3d()}, {0.5, SE3d()}, {1.0, SE3d()}};
  EXPECT_NO_THROW(fit_spline(ok));
  auto expect_error = [](std::vector<PoseSample> s, const std::string& where) {
    try {
      fit_spline(s, {}, "truth.tum");
      FAIL() << "no error for " << where;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "truth.tum");
      EXPECT_EQ(e.where(), where) << e.what();
    }
  };
  expect_error({{0.0, SE3d()}}, "samples");
  auto backwards = ok;
  backwards[2].t = 0.4;
  expect_error(backwards, "sample 2");
  auto repeated = ok;
  repeated[1].t = 0.0;
  expect_error(repeated, "sample 1");
  auto nan = ok;
  nan[1].pose.t.x() = std::nan("");
  expect_error(nan, "sample 1");
  auto not_unit = ok;
  not_unit[2].pose.q.coeffs() *= 2.0;
  expect_error(not_unit, "sample 2");
  SplineFitConfig bad_dt;
  bad_dt.dt_s = 0.0;
  EXPECT_THROW(fit_spline(ok, bad_dt), InputError);
}

}  // namespace
}  // namespace georeg::geometry
