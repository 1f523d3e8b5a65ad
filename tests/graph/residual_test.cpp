// Each residual's AutoDiff Jacobian against central finite differences, in the
// tangent space of the knot / anchor manifolds (what the optimizer uses).
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "georeg/graph/cost_functors.h"
#include "georeg/graph/knot_window.h"
#include "georeg/graph/analytic_pair_cost.h"
#include "georeg/graph/split_cost.h"
#include "synthetic_flight.h"

namespace georeg::graph {
namespace {

using KnotManifold = ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>;

struct Block {
  std::vector<double> x;
  bool is_pose = true;  ///< 7-D quaternion+position (else Euclidean)
};

/// Max |J_autodiff * PlusJacobian - J_central| over all blocks, relative to max(1, |J|).
double jacobian_error(const ceres::CostFunction& cost, std::vector<Block> blocks, double h = 1e-6) {
  const int m = cost.num_residuals();
  const KnotManifold manifold{ceres::EigenQuaternionManifold{}, ceres::EuclideanManifold<3>{}};
  std::vector<const double*> ptrs;
  for (auto& b : blocks) ptrs.push_back(b.x.data());
  std::vector<std::vector<double>> J(blocks.size());
  std::vector<double*> jp;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    J[i].assign(static_cast<std::size_t>(m) * blocks[i].x.size(), 0.0);
    jp.push_back(J[i].data());
  }
  std::vector<double> r0(static_cast<std::size_t>(m));
  EXPECT_TRUE(cost.Evaluate(ptrs.data(), r0.data(), jp.data()));
  double worst = 0.0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const int n = static_cast<int>(blocks[i].x.size());
    const int tn = blocks[i].is_pose ? 6 : n;
    Eigen::MatrixXd Ja = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        J[i].data(), m, n);
    Eigen::MatrixXd plus = Eigen::MatrixXd::Identity(n, tn);
    if (blocks[i].is_pose) {
      Eigen::Matrix<double, 7, 6, Eigen::RowMajor> pj;
      manifold.PlusJacobian(blocks[i].x.data(), pj.data());
      plus = pj;
    }
    const Eigen::MatrixXd Jt = Ja * plus;
    const std::vector<double> x0 = blocks[i].x;
    for (int k = 0; k < tn; ++k) {
      std::vector<double> rp(static_cast<std::size_t>(m)), rm(static_cast<std::size_t>(m));
      Eigen::VectorXd d = Eigen::VectorXd::Zero(tn);
      for (int s = 0; s < 2; ++s) {
        d[k] = s == 0 ? h : -h;
        if (blocks[i].is_pose)
          manifold.Plus(x0.data(), d.data(), blocks[i].x.data());
        else
          for (int j = 0; j < n; ++j) blocks[i].x[j] = x0[j] + d[j];
        EXPECT_TRUE(cost.Evaluate(ptrs.data(), s == 0 ? rp.data() : rm.data(), nullptr));
      }
      blocks[i].x = x0;
      for (int r = 0; r < m; ++r) {
        const double num = (rp[r] - rm[r]) / (2 * h);
        worst = std::max(worst, std::abs(num - Jt(r, k)) / std::max(1.0, std::abs(Jt(r, k))));
      }
    }
  }
  return worst;
}

/// Residual and ambient Jacobians of a cost (block `skip` passed as nullptr, i.e. constant).
struct Evaluated {
  std::vector<double> r;
  std::vector<std::vector<double>> J;
};
Evaluated evaluate(const ceres::CostFunction& cost, const std::vector<Block>& blocks, int skip = -1) {
  Evaluated e;
  e.r.assign(static_cast<std::size_t>(cost.num_residuals()), 0.0);
  std::vector<const double*> ptrs;
  std::vector<double*> jp;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    ptrs.push_back(blocks[i].x.data());
    // Poisoned so a block the cost forgets to write shows up.
    e.J.emplace_back(static_cast<std::size_t>(cost.num_residuals()) * blocks[i].x.size(), 1e300);
  }
  for (std::size_t i = 0; i < blocks.size(); ++i) jp.push_back(static_cast<int>(i) == skip ? nullptr : e.J[i].data());
  EXPECT_TRUE(cost.Evaluate(ptrs.data(), e.r.data(), jp.data()));
  return e;
}

/// Max relative difference of residuals and (non-skipped) Jacobians of two costs on the same blocks.
double max_difference(const ceres::CostFunction& a, const ceres::CostFunction& b, const std::vector<Block>& blocks,
                      int skip = -1) {
  const Evaluated ea = evaluate(a, blocks), eb = evaluate(b, blocks, skip);
  double worst = 0.0;
  auto cmp = [&](double x, double y) { worst = std::max(worst, std::abs(x - y) / std::max(1.0, std::abs(x))); };
  for (std::size_t r = 0; r < ea.r.size(); ++r) cmp(ea.r[r], eb.r[r]);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    for (std::size_t k = 0; k < ea.J[i].size(); ++k) cmp(ea.J[i][k], eb.J[i][k]);
  }
  // Residual-only evaluation agrees too.
  std::vector<const double*> ptrs;
  for (const auto& bl : blocks) ptrs.push_back(bl.x.data());
  std::vector<double> r(ea.r.size());
  EXPECT_TRUE(b.Evaluate(ptrs.data(), r.data(), nullptr));
  for (std::size_t k = 0; k < r.size(); ++k) cmp(ea.r[k], r[k]);
  return worst;
}

/// Max relative difference of residuals and tangent Jacobians (ambient J x
/// PlusJacobian) of two costs on the same blocks; block `skip` passed as nullptr to b.
double max_tangent_difference(const ceres::CostFunction& a, const ceres::CostFunction& b,
                              const std::vector<Block>& blocks, int skip = -1) {
  const KnotManifold manifold{ceres::EigenQuaternionManifold{}, ceres::EuclideanManifold<3>{}};
  const Evaluated ea = evaluate(a, blocks), eb = evaluate(b, blocks, skip);
  const int m = a.num_residuals();
  double worst = 0.0;
  auto cmp = [&](double x, double y) { worst = std::max(worst, std::abs(x - y) / std::max(1.0, std::abs(x))); };
  for (std::size_t r = 0; r < ea.r.size(); ++r) cmp(ea.r[r], eb.r[r]);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    const int n = static_cast<int>(blocks[i].x.size());
    using RM = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::MatrixXd Ja = Eigen::Map<const RM>(ea.J[i].data(), m, n), Jb = Eigen::Map<const RM>(eb.J[i].data(), m, n);
    if (blocks[i].is_pose) {
      Eigen::Matrix<double, 7, 6, Eigen::RowMajor> pj;
      manifold.PlusJacobian(blocks[i].x.data(), pj.data());
      Ja = Ja * pj;
      Jb = Jb * pj;
    }
    for (int r = 0; r < Ja.rows(); ++r)
      for (int c = 0; c < Ja.cols(); ++c) cmp(Ja(r, c), Jb(r, c));
  }
  std::vector<const double*> ptrs;
  for (const auto& bl : blocks) ptrs.push_back(bl.x.data());
  std::vector<double> r(ea.r.size());
  EXPECT_TRUE(b.Evaluate(ptrs.data(), r.data(), nullptr));
  for (std::size_t k = 0; k < r.size(); ++k) cmp(ea.r[k], r[k]);
  return worst;
}

Block knot_block(const geometry::SE3d& T) {
  Block b;
  b.x.resize(7);
  T.to_array(b.x.data());
  return b;
}

class ResidualTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int k = 0; k < 12; ++k) {
      geometry::Vec6<double> xi;
      for (int j = 0; j < 6; ++j) xi[j] = n(rng) * (j < 3 ? 2.0 : 0.4);
      knots.push_back(geometry::se3::exp(xi) * testing::true_pose(0.1 * k));
    }
    spline = geometry::CubicBSpline(0.0, 0.1, knots);
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random();
    sqrt_info6 = A * A.transpose() + Eigen::Matrix<double, 6, 6>::Identity();
  }
  std::vector<geometry::SE3d> knots;
  geometry::CubicBSpline spline;
  Eigen::Matrix<double, 6, 6> sqrt_info6;
  geometry::SE3d T_a = geometry::SE3d(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1).normalized())),
                                      Eigen::Vector3d(50, -20, 3));
};

TEST_F(ResidualTest, AbsolutePoseJacobianMatchesFiniteDifferences) {
  const KnotWindow w = knot_window(spline, 0.43);
  AbsolutePoseCost f;
  f.u = w.u;
  f.T_abs_inv = (T_a * spline.pose(0.43) * geometry::se3::exp(geometry::Vec6<double>(geometry::Vec6<double>::Constant(0.05)))).inverse();
  f.sqrt_information = sqrt_info6;
  std::unique_ptr<ceres::CostFunction> cost(make_cost<4, kAnchorSize>(f));
  std::vector<Block> b;
  for (int j = 0; j < 4; ++j) b.push_back(knot_block(knots[w.first_knot + j]));
  b.push_back(knot_block(T_a));
  EXPECT_LT(jacobian_error(*cost, b), 1e-6);
}

TEST_F(ResidualTest, AbsolutePositionJacobianMatchesFiniteDifferences) {
  const KnotWindow w = knot_window(spline, 0.31);
  AbsolutePositionCost f;
  f.u = w.u;
  f.p_abs = T_a * spline.position(0.31) + Eigen::Vector3d(0.3, -0.2, 0.1);
  f.sqrt_information = Eigen::Matrix3d::Identity() * 2.0;
  std::unique_ptr<ceres::CostFunction> cost(make_cost<4, kAnchorSize>(f));
  std::vector<Block> b;
  for (int j = 0; j < 4; ++j) b.push_back(knot_block(knots[w.first_knot + j]));
  b.push_back(knot_block(T_a));
  EXPECT_LT(jacobian_error(*cost, b), 1e-6);
}

// Overlapping windows (shared knots, 5 blocks) and disjoint ones (8 blocks).
TEST_F(ResidualTest, RelativeJacobianMatchesFiniteDifferences) {
  for (const auto& [ta, tb] : {std::pair{0.22, 0.33}, std::pair{0.15, 0.78}}) {
    const KnotPair kp = knot_pair(knot_window(spline, ta), knot_window(spline, tb));
    RelativePoseCost f;
    f.slots_a = kp.slots_a;
    f.slots_b = kp.slots_b;
    f.u_a = kp.a.u;
    f.u_b = kp.b.u;
    f.T_meas_inv = (spline.pose(ta).inverse() * spline.pose(tb) *
                    geometry::se3::exp(geometry::Vec6<double>(geometry::Vec6<double>::Constant(-0.03))))
                       .inverse();
    f.sqrt_information = sqrt_info6;
    std::unique_ptr<ceres::CostFunction> cost(make_pair_cost(f, kp.knots.size()));
    ASSERT_NE(cost, nullptr);
    std::vector<Block> b;
    for (std::size_t k : kp.knots) b.push_back(knot_block(knots[k]));
    EXPECT_LT(jacobian_error(*cost, b), 1e-6) << "t_a " << ta << " t_b " << tb << " knots " << kp.knots.size();
  }
}

TEST_F(ResidualTest, KnotPairSharesKnots) {
  const KnotPair near = knot_pair(knot_window(spline, 0.22), knot_window(spline, 0.33));
  EXPECT_EQ(near.knots.size(), 5u);
  EXPECT_EQ(near.slots_b[0], 1);
  const KnotPair far = knot_pair(knot_window(spline, 0.15), knot_window(spline, 0.78));
  EXPECT_EQ(far.knots.size(), 8u);
  EXPECT_EQ(far.slots_b[0], 4);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(far.knots[static_cast<std::size_t>(far.slots_b[j])], far.b.first_knot + j);
}

TEST_F(ResidualTest, ImuJacobianMatchesFiniteDifferences) {
  std::vector<sensors::ImuSample> imu;
  for (int i = 0; i <= 60; ++i) {
    sensors::ImuSample s;
    s.t = 0.2 + 0.005 * i;
    s.gyro = Eigen::Vector3d(0.1, -0.2, 0.3) * std::sin(3.0 * s.t);
    s.accel = Eigen::Vector3d(0.5, 0.2, 9.8) + Eigen::Vector3d(0.3, 0.1, -0.2) * std::cos(2.0 * s.t);
    imu.push_back(s);
  }
  const sensors::ImuPreintegration pre =
      sensors::preintegrate(imu, 0.2, 0.5, Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0, 0.02, 0), {});
  const KnotPair kp = knot_pair(knot_window(spline, 0.2), knot_window(spline, 0.5));
  ImuCost f;
  f.slots_a = kp.slots_a;
  f.slots_b = kp.slots_b;
  f.u_a = kp.a.u;
  f.u_b = kp.b.u;
  f.knot_dt = spline.dt();
  f.bias_block = static_cast<int>(kp.knots.size());
  f.preintegration = &pre;
  Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Random();
  f.sqrt_information = A + 3.0 * Eigen::Matrix<double, 9, 9>::Identity();
  std::unique_ptr<ceres::CostFunction> cost(make_pair_cost<kBiasSize>(f, kp.knots.size()));
  ASSERT_NE(cost, nullptr);
  std::vector<Block> b;
  for (std::size_t k : kp.knots) b.push_back(knot_block(knots[k]));
  b.push_back({{0.02, -0.01, 0.005, 0.1, -0.05, 0.2}, false});
  EXPECT_LT(jacobian_error(*cost, b), 1e-5);
}

TEST_F(ResidualTest, PriorsJacobianMatchFiniteDifferences) {
  AnchorTiltCost tilt;
  std::unique_ptr<ceres::CostFunction> c1(make_cost<0, kAnchorSize>(tilt));
  EXPECT_LT(jacobian_error(*c1, {knot_block(T_a)}), 1e-6);
  KnotPriorCost prior;
  prior.prior = knots[3];
  std::unique_ptr<ceres::CostFunction> c2(make_cost<1>(prior));
  EXPECT_LT(jacobian_error(*c2, {knot_block(knots[4])}), 1e-6);
  KnotSmoothnessCost smooth;
  std::unique_ptr<ceres::CostFunction> c4(make_cost<3>(smooth));
  EXPECT_LT(jacobian_error(*c4, {knot_block(knots[2]), knot_block(knots[3]), knot_block(knots[4])}), 1e-6);
  BiasWalkCost walk;
  walk.inv_sigma << 1, 2, 3, 4, 5, 6;
  std::unique_ptr<ceres::CostFunction> c3(make_cost<0, kBiasSize, kBiasSize>(walk));
  EXPECT_LT(jacobian_error(*c3, {{{1, 2, 3, 4, 5, 6}, false}, {{0, 1, 0, 1, 0, 1}, false}}), 1e-6);
}

// The split-Jacobian costs used by the graph (split_cost.h) give the same
// residual and ambient Jacobian as plain AutoDiff over all knots, also with a
// constant (nullptr) knot block, and match finite differences on the manifold.
TEST_F(ResidualTest, SplitRelativeCostMatchesAutoDiff) {
  for (const auto& [ta, tb] : {std::pair{0.22, 0.33}, std::pair{0.15, 0.78}, std::pair{0.41, 0.44}}) {
    const KnotPair kp = knot_pair(knot_window(spline, ta), knot_window(spline, tb));
    RelativePoseCost f;
    f.slots_a = kp.slots_a;
    f.slots_b = kp.slots_b;
    f.u_a = kp.a.u;
    f.u_b = kp.b.u;
    f.T_meas_inv = (spline.pose(ta).inverse() * spline.pose(tb) *
                    geometry::se3::exp(geometry::Vec6<double>(geometry::Vec6<double>::Constant(0.02))))
                       .inverse();
    f.sqrt_information = sqrt_info6;
    std::unique_ptr<ceres::CostFunction> ad(make_pair_cost(f, kp.knots.size()));
    std::unique_ptr<ceres::CostFunction> split(make_split_pair_cost(f, kp.knots.size()));
    ASSERT_NE(split, nullptr);
    ASSERT_EQ(split->parameter_block_sizes(), ad->parameter_block_sizes());
    std::vector<Block> b;
    for (std::size_t k : kp.knots) b.push_back(knot_block(knots[k]));
    EXPECT_LT(max_difference(*ad, *split, b), 1e-10) << "t_a " << ta << " t_b " << tb;
    EXPECT_LT(max_difference(*ad, *split, b, 1), 1e-10) << "constant block, t_a " << ta << " t_b " << tb;
    EXPECT_LT(jacobian_error(*split, b), 1e-6);
    // Analytic windows (analytic_pair_cost.h): the same tangent Jacobians, and finite differences.
    std::unique_ptr<ceres::CostFunction> an(make_analytic_pair_cost(f, kp.knots.size(), spline.dt()));
    ASSERT_NE(an, nullptr);
    ASSERT_EQ(an->parameter_block_sizes(), ad->parameter_block_sizes());
    EXPECT_LT(max_tangent_difference(*ad, *an, b), 1e-9) << "t_a " << ta << " t_b " << tb;
    EXPECT_LT(max_tangent_difference(*ad, *an, b, 1), 1e-9) << "constant block, t_a " << ta << " t_b " << tb;
    EXPECT_LT(jacobian_error(*an, b), 1e-6);
  }
  RelativePoseCost f;
  EXPECT_EQ(make_analytic_pair_cost(f, 3, 0.1), nullptr);
  EXPECT_EQ(make_split_pair_cost(f, 3), nullptr);
  EXPECT_EQ(make_split_pair_cost(f, 9), nullptr);
}

TEST_F(ResidualTest, SplitImuCostMatchesAutoDiff) {
  std::vector<sensors::ImuSample> imu;
  for (int i = 0; i <= 80; ++i) {
    sensors::ImuSample s;
    s.t = 0.15 + 0.005 * i;
    s.gyro = Eigen::Vector3d(0.2, -0.1, 0.4) * std::cos(2.0 * s.t);
    s.accel = Eigen::Vector3d(0.3, -0.4, 9.7) + Eigen::Vector3d(0.2, 0.3, -0.1) * std::sin(3.0 * s.t);
    imu.push_back(s);
  }
  for (const auto& [ta, tb] : {std::pair{0.15, 0.55}, std::pair{0.15, 0.25}}) {
    const sensors::ImuPreintegration p2 =
        sensors::preintegrate(imu, ta, tb, Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0, 0.02, 0), {});
    const KnotPair kp = knot_pair(knot_window(spline, ta), knot_window(spline, tb));
    ImuCost f;
    f.slots_a = kp.slots_a;
    f.slots_b = kp.slots_b;
    f.u_a = kp.a.u;
    f.u_b = kp.b.u;
    f.knot_dt = spline.dt();
    f.bias_block = static_cast<int>(kp.knots.size());
    f.preintegration = &p2;
    Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Random();
    f.sqrt_information = A + 3.0 * Eigen::Matrix<double, 9, 9>::Identity();
    std::unique_ptr<ceres::CostFunction> ad(make_pair_cost<kBiasSize>(f, kp.knots.size()));
    std::unique_ptr<ceres::CostFunction> split(make_split_pair_cost(f, kp.knots.size()));
    ASSERT_NE(split, nullptr);
    ASSERT_EQ(split->parameter_block_sizes(), ad->parameter_block_sizes());
    std::vector<Block> b;
    for (std::size_t k : kp.knots) b.push_back(knot_block(knots[k]));
    b.push_back({{0.02, -0.01, 0.005, 0.1, -0.05, 0.2}, false});
    EXPECT_LT(max_difference(*ad, *split, b), 1e-10) << kp.knots.size() << " knots";
    EXPECT_LT(max_difference(*ad, *split, b, 0), 1e-10) << "constant first knot";
    EXPECT_LT(max_difference(*ad, *split, b, static_cast<int>(kp.knots.size())), 1e-10) << "constant bias";
    EXPECT_LT(jacobian_error(*split, b), 1e-5);
    std::unique_ptr<ceres::CostFunction> an(make_analytic_pair_cost(f, kp.knots.size(), spline.dt()));
    ASSERT_NE(an, nullptr);
    EXPECT_LT(max_tangent_difference(*ad, *an, b), 1e-9) << kp.knots.size() << " knots";
    EXPECT_LT(max_tangent_difference(*ad, *an, b, 0), 1e-9) << "constant first knot";
    EXPECT_LT(max_tangent_difference(*ad, *an, b, static_cast<int>(kp.knots.size())), 1e-9) << "constant bias";
    EXPECT_LT(jacobian_error(*an, b), 1e-5);
  }
}

// The residual is zero at the truth and grows with a perturbation: guards the sign/frame conventions.
TEST_F(ResidualTest, ResidualsVanishAtConsistentMeasurements) {
  const double t = 0.47;
  const KnotWindow w = knot_window(spline, t);
  AbsolutePoseCost f;
  f.u = w.u;
  f.T_abs_inv = (T_a * spline.pose(t)).inverse();
  std::unique_ptr<ceres::CostFunction> cost(make_cost<4, kAnchorSize>(f));
  std::vector<std::vector<double>> x;
  for (int j = 0; j < 4; ++j) {
    x.emplace_back(7);
    knots[w.first_knot + j].to_array(x.back().data());
  }
  x.emplace_back(7);
  T_a.to_array(x.back().data());
  std::vector<const double*> p;
  for (auto& v : x) p.push_back(v.data());
  double r[6];
  ASSERT_TRUE(cost->Evaluate(p.data(), r, nullptr));
  EXPECT_LT((Eigen::Map<Eigen::Matrix<double, 6, 1>>(r).norm()), 1e-9);
  x.back()[4] += 0.5;  // anchor x + 0.5 m -> translation residual 0.5 m along the rotated axis
  ASSERT_TRUE(cost->Evaluate(p.data(), r, nullptr));
  EXPECT_NEAR((Eigen::Map<Eigen::Matrix<double, 6, 1>>(r).head<3>().norm()), 0.5, 1e-9);
}

}  // namespace
}  // namespace georeg::graph
