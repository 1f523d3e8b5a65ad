#include "georeg/geometry/b_spline.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace georeg::geometry {

SplineBasis spline_basis(double u) {
  SplineBasis B;
  detail::cumulative_basis(u, B.cumulative.data(), B.d_cumulative.data(), B.dd_cumulative.data());
  // B_j = B~_j - B~_{j+1}, B~_4 = 0.
  for (int j = 0; j < kSplineOrder; ++j) {
    const bool last = j + 1 == kSplineOrder;
    B.value[j] = B.cumulative[j] - (last ? 0.0 : B.cumulative[j + 1]);
    B.d_value[j] = B.d_cumulative[j] - (last ? 0.0 : B.d_cumulative[j + 1]);
    B.dd_value[j] = B.dd_cumulative[j] - (last ? 0.0 : B.dd_cumulative[j + 1]);
  }
  return B;
}

CubicBSpline::CubicBSpline(double t0, double dt, const std::vector<SE3d>& knots) : t0_(t0), dt_(dt) {
  if (!std::isfinite(t0) || !std::isfinite(dt) || !(dt > 0.0)) {
    std::ostringstream os;
    os << "CubicBSpline: need finite t0 and dt > 0, got t0=" << t0 << " dt=" << dt;
    throw std::invalid_argument(os.str());
  }
  if (knots.size() < static_cast<std::size_t>(kSplineOrder)) {
    throw std::invalid_argument("CubicBSpline: need at least 4 knots, got " +
                                std::to_string(knots.size()));
  }
  data_.resize(kKnotSize * knots.size());
  for (std::size_t k = 0; k < knots.size(); ++k) set_knot(k, knots[k]);
}

double CubicBSpline::t_max() const {
  const std::size_t n = num_knots();
  return n < 3 ? t0_ : t0_ + static_cast<double>(n - 3) * dt_;
}

SplineSegment CubicBSpline::segment(double t) const {
  if (!contains(t)) {
    std::ostringstream os;
    os.precision(17);
    os << "CubicBSpline: t=" << t << " outside the valid range [" << t_min() << ", " << t_max()
       << "]";
    throw std::out_of_range(os.str());
  }
  const double s = (t - t0_) / dt_;
  const std::size_t last = num_knots() - kSplineOrder;
  const double fl = std::floor(s);
  std::size_t i = fl <= 0.0 ? 0 : static_cast<std::size_t>(fl);
  if (i > last) i = last;
  SplineSegment seg;
  seg.first_knot = i;
  seg.u = std::clamp(s - static_cast<double>(i), 0.0, 1.0);
  return seg;
}

SE3d CubicBSpline::knot(std::size_t k) const {
  if (k >= num_knots()) throw std::out_of_range("CubicBSpline: knot " + std::to_string(k) + " of " +
                                                std::to_string(num_knots()));
  return SE3d::from_array(knot_data(k));
}

void CubicBSpline::set_knot(std::size_t k, const SE3d& value) {
  if (k >= num_knots()) throw std::out_of_range("CubicBSpline: knot " + std::to_string(k) + " of " +
                                                std::to_string(num_knots()));
  SE3d v = value.normalized();
  if (v.q.w() < 0.0) v.q.coeffs() = -v.q.coeffs();
  v.to_array(knot_data(k));
}

namespace {

/// Everything the rotation part needs for one segment (Sommer CVPR'20 / Basalt).
struct RotationSegment {
  SplineBasis B;
  Eigen::Quaterniond R0;                        // R_i
  std::array<Eigen::Vector3d, 4> d;             // d_j = Log(R_{i+j-1}^-1 R_{i+j}), j = 1..3
  std::array<Eigen::Quaterniond, 4> A;          // A_j = Exp(B~_j d_j), j = 1..3
  std::array<Eigen::Matrix3d, 5> P;             // P_j = A_{j+1} ... A_3 (rotation matrices), P_3 = I
};

RotationSegment rotation_segment(const CubicBSpline& s, const SplineSegment& seg) {
  RotationSegment r;
  r.B = spline_basis(seg.u);
  std::array<Eigen::Quaterniond, 4> R;
  for (int j = 0; j < kSplineOrder; ++j) R[j] = detail::knot_rotation(s.knot_data(seg.first_knot + j));
  r.R0 = R[0];
  for (int j = 1; j < kSplineOrder; ++j) {
    r.d[j] = so3::log(Eigen::Quaterniond(R[j - 1].conjugate() * R[j]));
    r.A[j] = so3::exp(Eigen::Vector3d(r.B.cumulative[j] * r.d[j]));
  }
  r.P[3] = Eigen::Matrix3d::Identity();
  for (int j = 2; j >= 0; --j) r.P[j] = r.A[j + 1].toRotationMatrix() * r.P[j + 1];
  return r;
}

Eigen::Quaterniond evaluate_rotation(const RotationSegment& r) {
  return (r.R0 * r.A[1] * r.A[2] * r.A[3]).normalized();
}

/// Chains d value / d d_j (j = 1..3) into d value / d delta_{i+m} (m = 0..3) using
/// d_j' = d_j + J_r^-1(d_j) delta_{i+j} - J_l^-1(d_j) delta_{i+j-1}.
void chain_to_knots(const RotationSegment& r, const std::array<Eigen::Matrix3d, 4>& d_d,
                    RotationJacobian* J) {
  for (int m = 0; m < kSplineOrder; ++m) J->d_rot[m].setZero();
  for (int j = 1; j < kSplineOrder; ++j) {
    J->d_rot[j] += d_d[j] * so3::right_jacobian_inv(r.d[j]);
    J->d_rot[j - 1] -= d_d[j] * so3::left_jacobian_inv(r.d[j]);
  }
}

}  // namespace

Eigen::Quaterniond CubicBSpline::rotation(double t, RotationJacobian* J) const {
  const SplineSegment seg = segment(t);
  const RotationSegment r = rotation_segment(*this, seg);
  if (J) {
    // R(t) = R_i A_1 A_2 A_3. A right increment eta_j of A_j moves R(t) by
    // Exp(P_j^T eta_j); A_j(d_j + e) ~= A_j Exp(B~_j J_r(B~_j d_j) e).
    std::array<Eigen::Matrix3d, 4> d_d;
    for (int j = 1; j < kSplineOrder; ++j) {
      const double b = r.B.cumulative[j];
      d_d[j] = r.P[j].transpose() * (b * so3::right_jacobian(Eigen::Vector3d(b * r.d[j])));
    }
    chain_to_knots(r, d_d, J);
    J->d_rot[0] += r.P[0].transpose();  // R_i <- R_i Exp(delta_i)
    J->first_knot = seg.first_knot;
  }
  return evaluate_rotation(r);
}

Eigen::Vector3d CubicBSpline::angular_velocity_body(double t, RotationJacobian* J) const {
  const SplineSegment seg = segment(t);
  const RotationSegment r = rotation_segment(*this, seg);
  const double inv_dt = 1.0 / dt_;
  // omega_{j+1} = A_j^T omega_j + dB~_j/dt d_j, omega_1 = 0.
  std::array<Eigen::Vector3d, 5> omega;
  omega[1].setZero();
  for (int j = 1; j < kSplineOrder; ++j) {
    omega[j + 1] = r.A[j].conjugate() * omega[j] + (r.B.d_cumulative[j] * inv_dt) * r.d[j];
  }
  if (J) {
    // d omega / d d_j = P_j^T (A_j^T hat(omega_j) B~_j J_l(B~_j d_j) + dB~_j/dt I).
    std::array<Eigen::Matrix3d, 4> d_d;
    for (int j = 1; j < kSplineOrder; ++j) {
      const double b = r.B.cumulative[j];
      const Eigen::Matrix3d inner =
          r.A[j].conjugate().toRotationMatrix() * so3::hat(omega[j]) * b *
              so3::left_jacobian(Eigen::Vector3d(b * r.d[j])) +
          (r.B.d_cumulative[j] * inv_dt) * Eigen::Matrix3d::Identity();
      d_d[j] = r.P[j].transpose() * inner;
    }
    chain_to_knots(r, d_d, J);
    J->first_knot = seg.first_knot;
  }
  return omega[4];
}

namespace {
Eigen::Vector3d weighted_positions(const CubicBSpline& s, std::size_t first,
                                   const std::array<double, kSplineOrder>& w) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int j = 0; j < kSplineOrder; ++j) out += w[j] * detail::knot_position(s.knot_data(first + j));
  return out;
}
}  // namespace

Eigen::Vector3d CubicBSpline::position(double t, PositionJacobian* J) const {
  const SplineSegment seg = segment(t);
  const SplineBasis B = spline_basis(seg.u);
  if (J) {
    J->first_knot = seg.first_knot;
    J->weight = B.value;
  }
  return weighted_positions(*this, seg.first_knot, B.value);
}

Eigen::Vector3d CubicBSpline::linear_velocity_world(double t, PositionJacobian* J) const {
  const SplineSegment seg = segment(t);
  const SplineBasis B = spline_basis(seg.u);
  std::array<double, kSplineOrder> w;
  for (int j = 0; j < kSplineOrder; ++j) w[j] = B.d_value[j] / dt_;
  if (J) {
    J->first_knot = seg.first_knot;
    J->weight = w;
  }
  return weighted_positions(*this, seg.first_knot, w);
}

Eigen::Vector3d CubicBSpline::linear_acceleration_world(double t, PositionJacobian* J) const {
  const SplineSegment seg = segment(t);
  const SplineBasis B = spline_basis(seg.u);
  std::array<double, kSplineOrder> w;
  for (int j = 0; j < kSplineOrder; ++j) w[j] = B.dd_value[j] / (dt_ * dt_);
  if (J) {
    J->first_knot = seg.first_knot;
    J->weight = w;
  }
  return weighted_positions(*this, seg.first_knot, w);
}

SE3d CubicBSpline::pose(double t, PoseJacobian* J) const {
  return SE3d(rotation(t, J ? &J->rotation : nullptr), position(t, J ? &J->position : nullptr));
}

}  // namespace georeg::geometry
