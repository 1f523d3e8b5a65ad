// Factor Jacobian, SE(3) retraction, robust kernels, association and reduction.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "georeg/surfel/association.h"
#include "georeg/surfel/registration.h"
#include "georeg/surfel/factor.h"
#include "georeg/surfel/reduction.h"
#include "georeg/surfel/robust_kernel.h"
#include "surfel/synthetic_scene.h"

namespace georeg::surfel {
namespace {

Eigen::Isometry3d random_pose(std::mt19937& rng, double t_scale = 5.0) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized();
  T.linear() = Eigen::AngleAxisd(1.3 * N(rng), axis).toRotationMatrix();
  T.translation() = t_scale * Eigen::Vector3d(N(rng), N(rng), N(rng));
  return T;
}

Eigen::Matrix4d hat6(const Vector6d& xi) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = -xi(5);
  m(0, 2) = xi(4);
  m(1, 0) = xi(5);
  m(1, 2) = -xi(3);
  m(2, 0) = -xi(4);
  m(2, 1) = xi(3);
  m.topRightCorner<3, 1>() = xi.head<3>();
  return m;
}

TEST(Factor, RetractIsTheSE3ExponentialOnTheRight) {
  std::mt19937 rng(1);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d T = random_pose(rng);
    Vector6d xi;
    for (int i = 0; i < 6; ++i) xi(i) = (trial < 5 ? 1e-6 : 0.7) * N(rng);
    const Eigen::Matrix4d expected = T.matrix() * hat6(xi).exp();  // matrix exponential
    EXPECT_LT((retract(T, xi).matrix() - expected).norm(), 1e-10) << "trial " << trial;
  }
  const Eigen::Isometry3d T = random_pose(rng);
  EXPECT_LT((retract(T, Vector6d::Zero()).matrix() - T.matrix()).norm(), 1e-12);
}

TEST(Factor, AnalyticJacobianMatchesCentralDifferences) {
  std::mt19937 rng(2);
  std::normal_distribution<double> N(0.0, 1.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d T = random_pose(rng);
    const Eigen::Vector3d mu_s = 10.0 * Eigen::Vector3d(N(rng), N(rng), N(rng));
    const Eigen::Vector3d mu_m = 10.0 * Eigen::Vector3d(N(rng), N(rng), N(rng));
    const Matrix36d J = surfel_jacobian(T, mu_s);
    Matrix36d Jn;
    for (int k = 0; k < 6; ++k) {
      Vector6d d = Vector6d::Zero();
      d(k) = h;
      Jn.col(k) = (surfel_residual(retract(T, d), mu_s, mu_m) -
                   surfel_residual(retract(T, -d), mu_s, mu_m)) / (2 * h);
    }
    EXPECT_LT((J - Jn).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + mu_s.norm())) << "trial " << trial;
  }
}

TEST(Factor, WeightIsTheInverseCombinedCovariance) {
  std::mt19937 rng(3);
  const Eigen::Isometry3d T = random_pose(rng);
  Eigen::Matrix3d A = Eigen::Matrix3d::Random(), B = Eigen::Matrix3d::Random();
  const Eigen::Matrix3d cs = A * A.transpose() + 0.1 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d cm = B * B.transpose() + 0.1 * Eigen::Matrix3d::Identity();
  const SurfelFactor f = linearize_factor(T, Eigen::Vector3d(1, 2, 3), cs, Eigen::Vector3d(0, 1, 0), cm);
  const Eigen::Matrix3d R = T.linear();
  EXPECT_LT((f.W * (cm + R * cs * R.transpose()) - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  EXPECT_LT((f.r - (T * Eigen::Vector3d(1, 2, 3) - Eigen::Vector3d(0, 1, 0))).norm(), 1e-12);
  EXPECT_NEAR(f.squared_mahalanobis(), f.r.dot(f.W * f.r), 1e-12);
}

TEST(RobustKernel, WeightIsTheDerivativeOfRho) {
  for (auto type : {RobustKernelType::kNone, RobustKernelType::kHuber, RobustKernelType::kCauchy,
                    RobustKernelType::kTukey}) {
    RobustKernelConfig k{type, 2.0};
    for (double s : {0.01, 0.5, 3.0, 3.9, 4.1, 10.0, 100.0}) {
      const double h = 1e-6 * s;
      const double num = (robust_rho(k, s + h) - robust_rho(k, s - h)) / (2 * h);
      EXPECT_NEAR(robust_weight(k, s), num, 1e-5) << static_cast<int>(type) << " s=" << s;
    }
    EXPECT_NEAR(robust_rho(k, 1e-8), 1e-8, 1e-12);  // ρ(s) ≈ s near 0
    EXPECT_NEAR(robust_weight(k, 0.0), 1.0, 1e-12);
  }
  // Outliers: Huber grows like √s, Cauchy like log s, Tukey is flat beyond k.
  EXPECT_NEAR(robust_weight({RobustKernelType::kHuber, 2.0}, 100.0), 0.2, 1e-12);
  EXPECT_NEAR(robust_weight({RobustKernelType::kCauchy, 2.0}, 100.0), 1.0 / 26.0, 1e-12);
  EXPECT_EQ(robust_weight({RobustKernelType::kTukey, 2.0}, 5.0), 0.0);
  EXPECT_EQ(robust_rho({RobustKernelType::kTukey, 2.0}, 5.0), 4.0 / 3.0);
}

Surfel make_surfel(const Eigen::Vector3d& mean, const Eigen::Matrix3d& cov) {
  Surfel s;
  s.mean = mean;
  s.cov = s.cov_reg = cov;
  s.count = 10;
  return s;
}

// An empty model map of one 1 m level (surfels from 3 points).
SurfelMap one_metre_map() {
  SurfelMapConfig cfg;
  cfg.cell_sizes_m = {1.0};
  cfg.min_points = 3;
  return SurfelMap(cfg);
}

// Model: a 1 m-grid map with hand-made surfels; check responsibilities.
TEST(Association, SoftResponsibilitiesAreTheNormalisedGaussianLikelihoods) {
  SurfelMap model = one_metre_map();
  // Two clusters of points → two surfels in cells (0,0,0) and (1,0,0).
  std::mt19937 rng(4);
  std::normal_distribution<double> N(0.0, 0.05);
  for (int i = 0; i < 200; ++i) {
    model.add(Eigen::Vector3d(0.5 + N(rng), 0.5 + N(rng), 0.5 + N(rng)));
    model.add(Eigen::Vector3d(1.5 + N(rng), 0.5 + N(rng), 0.5 + 2 * N(rng)));
  }
  model.add(Eigen::Vector3d(5.5, 5.5, 5.5));  // far, too few points: never a candidate
  model.finalize();
  ASSERT_EQ(model.surfels(0).size(), 2u);
  const std::vector<Surfel> scene = {make_surfel({0.9, 0.5, 0.5}, 0.01 * Eigen::Matrix3d::Identity()),
                                     make_surfel({20.0, 0.0, 0.0}, 0.01 * Eigen::Matrix3d::Identity())};
  AssociationConfig ac;
  ac.min_responsibility = 0.0;
  const auto soft = associate(scene, model, 0, Eigen::Isometry3d::Identity(), ac);
  ASSERT_EQ(soft.size(), 2u);  // scene surfel 1 has no neighbours
  double lik[2], sum = 0.0;
  for (int j = 0; j < 2; ++j) {
    const Surfel& m = model.surfels(0)[soft[j].model];
    const Eigen::Matrix3d C = m.cov_reg + scene[0].cov_reg;
    const Eigen::Vector3d r = scene[0].mean - m.mean;
    lik[j] = std::exp(-0.5 * r.dot(C.inverse() * r)) / std::sqrt(C.determinant());
    sum += lik[j];
    EXPECT_LT((soft[j].W - C.inverse()).norm(), 1e-9 * C.inverse().norm());
    EXPECT_EQ(soft[j].scene, 0u);
  }
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(soft[j].weight, lik[j] / sum, 1e-12);
  EXPECT_NEAR(soft[0].weight + soft[1].weight, 1.0, 1e-12);
  // Hard: the most likely one, weight 1.
  ac.type = AssociationType::kHard;
  const auto hard = associate(scene, model, 0, Eigen::Isometry3d::Identity(), ac);
  ASSERT_EQ(hard.size(), 1u);
  EXPECT_EQ(hard[0].model, lik[0] > lik[1] ? soft[0].model : soft[1].model);
  EXPECT_EQ(hard[0].weight, 1.0);
  // Pruning: a threshold above the smaller responsibility keeps one pair.
  ac.type = AssociationType::kSoft;
  ac.min_responsibility = std::min(soft[0].weight, soft[1].weight) + 1e-9;
  EXPECT_EQ(associate(scene, model, 0, Eigen::Isometry3d::Identity(), ac).size(), 1u);
}

TEST(Association, HardPicksTheMostLikelyCandidateOfAllNeighbours) {
  // Many overlapping candidates of different shapes: the hard association must
  // be the argmax of log N(r; 0, C) over SurfelMap::neighbours, with W = C^-1
  // (plane_ratio > 0: n n^T / n^T C n for a planar winner), for any pose; with
  // model_sigma_m, C includes sigma^2 n_m n_m^T.
  SurfelMap model = one_metre_map();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(0.0, 4.0);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int i = 0; i < 6000; ++i) {
    const Eigen::Vector3d p(U(rng), U(rng), 0.3 * U(rng));
    model.add(Eigen::Vector3d(p.x(), p.y(), p.x() < 2.0 ? 0.05 * N(rng) + 0.5 : p.z()));  // planes and blobs
  }
  model.finalize();
  ASSERT_GT(model.surfels(0).size(), 20u);
  std::vector<Surfel> scene;
  for (int i = 0; i < 300; ++i) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Random() * 0.1;
    scene.push_back(make_surfel({U(rng), U(rng), 0.3 * U(rng)}, A * A.transpose() + 1e-3 * Eigen::Matrix3d::Identity()));
  }
  const Eigen::Isometry3d T = Eigen::Translation3d(0.05, -0.03, 0.02) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ());
  for (const auto& setting : {std::pair{0.0, 0.0}, std::pair{0.1, 0.0}, std::pair{0.0, 0.2}, std::pair{0.1, 0.2}}) {
    const double plane_ratio = setting.first, model_sigma = setting.second;
    AssociationConfig ac = hard_nearest_cells();
    ac.plane_ratio = plane_ratio;
    ac.model_sigma_m = model_sigma;
    const auto combined = [&](const Surfel& m, const Surfel& s) {
      return Eigen::Matrix3d(m.cov_reg + T.linear() * s.cov_reg * T.linear().transpose() +
                             model_sigma * model_sigma * m.normal * m.normal.transpose());
    };
    const auto hard = associate(scene, model, 0, T, ac);
    std::size_t checked = 0;
    for (const auto& a : hard) {
      const Surfel& s = scene[a.scene];
      const Eigen::Vector3d q = T * s.mean;
      std::vector<std::uint32_t> nb(kMaxNeighbours);
      nb.resize(model.neighbours(0, q, ac.neighbourhood, nb.data()));
      double best = -1e300;
      std::uint32_t arg = 0;
      for (std::uint32_t mi : nb) {
        const Surfel& m = model.surfels(0)[mi];
        const Eigen::Matrix3d C = combined(m, s);
        const Eigen::Vector3d r = q - m.mean;
        const double l = -0.5 * r.dot(C.inverse() * r) - 0.5 * std::log(C.determinant());
        if (l > best) {
          best = l;
          arg = mi;
        }
      }
      ASSERT_EQ(a.model, arg) << "scene surfel " << a.scene;
      const Surfel& m = model.surfels(0)[arg];
      const Eigen::Matrix3d C = combined(m, s);
      const bool planar = plane_ratio > 0.0 && m.eigenvalues(0) <= plane_ratio * m.eigenvalues(1);
      const Eigen::Matrix3d W =
          planar ? Eigen::Matrix3d(m.normal * m.normal.transpose() / m.normal.dot(C * m.normal)) : C.inverse();
      EXPECT_LT((a.W - W).norm(), 1e-9 * W.norm());
      EXPECT_EQ(a.weight, 1.0);
      ++checked;
    }
    EXPECT_GT(checked, 200u);
  }
}

TEST(Reduction, GradientAndCostMatchNumericalDerivatives) {
  using namespace testing;
  auto pts = sample(city_block(10.0), 10.0, 0.01, 5);
  SurfelMapConfig cfg;
  cfg.cell_sizes_m = {2.0};
  SurfelMap model(cfg), scene(cfg);
  model.add(pts, Eigen::Isometry3d::Identity());
  model.finalize();
  const Eigen::Isometry3d T = make_pose({0.3, -0.2, 0.1}, 1, 2, 3);
  scene.add(sample(city_block(10.0), 10.0, 0.01, 6), T.inverse());
  scene.finalize();
  const Eigen::Isometry3d T0 = make_pose({0.1, 0.1, 0.0}, 0, 0, 1);  // not the optimum
  const auto assoc = associate(scene.surfels(0), model, 0, T0, {});
  ASSERT_GT(assoc.size(), 50u);
  for (auto type : {RobustKernelType::kNone, RobustKernelType::kCauchy, RobustKernelType::kHuber}) {
    const RobustKernelConfig k{type, 1.0};
    const LinearSystem sys = linearize(scene.surfels(0), model.surfels(0), assoc, T0, k);
    EXPECT_EQ(sys.num_factors, assoc.size());
    // Reference: Σ ω JᵀWJ, Σ ω JᵀWr from the per-factor linearisation.
    Matrix6d H_ref = Matrix6d::Zero();
    Vector6d b_ref = Vector6d::Zero();
    for (const auto& a : assoc) {
      const Surfel &s = scene.surfels(0)[a.scene], &m = model.surfels(0)[a.model];
      SurfelFactor f = linearize_factor(T0, s.mean, s.cov_reg, m.mean, m.cov_reg);
      f.W = a.W;
      const double omega = a.weight * robust_weight(k, f.squared_mahalanobis());
      H_ref += omega * f.J.transpose() * f.W * f.J;
      b_ref += omega * f.J.transpose() * f.W * f.r;
    }
    EXPECT_LT((sys.H - H_ref).norm(), 1e-9 * H_ref.norm());
    EXPECT_LT((sys.b - b_ref).norm(), 1e-9 * (1.0 + b_ref.norm()));
    EXPECT_NEAR(sys.cost, evaluate_cost(scene.surfels(0), model.surfels(0), assoc, T0, k), 1e-9 * sys.cost);
    // b = ∂cost/∂δ (the cost is ½ Σ w ρ(e²), with the IRLS weight ρ').
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Vector6d d = Vector6d::Zero();
      d(i) = h;
      const double num = (evaluate_cost(scene.surfels(0), model.surfels(0), assoc, retract(T0, d), k) -
                          evaluate_cost(scene.surfels(0), model.surfels(0), assoc, retract(T0, -d), k)) /
                         (2 * h);
      EXPECT_NEAR(sys.b(i), num, 1e-4 * (1.0 + std::abs(num))) << "kernel " << static_cast<int>(type) << " i=" << i;
    }
    EXPECT_TRUE(sys.H.isApprox(sys.H.transpose(), 1e-12));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(sys.H).eigenvalues()(0), 0.0);
    if (type == RobustKernelType::kNone) {
      // Without a kernel the cost is quadratic in r: H is the Gauss-Newton Hessian ΣJᵀWJ,
      // which matches the numerical Hessian of the cost up to the (small) second-order terms.
      Matrix6d Hn;
      for (int i = 0; i < 6; ++i) {
        Vector6d d = Vector6d::Zero();
        d(i) = h;
        const auto sp = linearize(scene.surfels(0), model.surfels(0), assoc, retract(T0, d), k);
        const auto sm = linearize(scene.surfels(0), model.surfels(0), assoc, retract(T0, -d), k);
        Hn.col(i) = (sp.b - sm.b) / (2 * h);
      }
      EXPECT_LT((0.5 * (Hn + Hn.transpose()) - sys.H).norm(), 0.05 * sys.H.norm());
    }
  }
  // Deterministic: bitwise identical on repetition (parallel deterministic reduce).
  const auto a = linearize(scene.surfels(0), model.surfels(0), assoc, T0, {});
  const auto b = linearize(scene.surfels(0), model.surfels(0), assoc, T0, {});
  EXPECT_EQ(a.H, b.H);
  EXPECT_EQ(a.b, b.b);
  EXPECT_EQ(a.cost, b.cost);
}

}  // namespace
}  // namespace georeg::surfel

// describe(): every tunable is visible to the config visitors, with a doc string.
namespace georeg::surfel {
namespace {
struct CollectingVisitor {
  std::vector<std::string> names;
  std::string prefix;
  struct Field {
    Field& range(double, double) { return *this; }
    Field& required() { return *this; }
  } f;
  template <class T>
  Field& field(const std::string& name, T&, const std::string& doc) {
    EXPECT_FALSE(doc.empty()) << name;
    names.push_back(prefix + name);
    return f;
  }
  template <class C>
  void section(const std::string& name, C& c, const std::string& doc) {
    EXPECT_FALSE(doc.empty()) << name;
    const std::string old = prefix;
    prefix += name + ".";
    describe(*this, c);
    prefix = old;
  }
};

TEST(Config, DescribeListsEveryTunable) {
  CollectingVisitor v;
  SurfelMapConfig m;
  describe(v, m);
  RegistrationConfig r;
  describe(v, r);
  const std::vector<std::string> expected = {
      "cell_sizes_m", "min_points", "min_sigma_rel", "min_eigen_ratio",
      "association.type", "association.neighbourhood", "association.min_responsibility",
      "association.plane_ratio", "association.model_sigma_m",
      "kernel.type", "kernel.scale",
      "lm.max_iterations", "lm.max_lambda_tries", "lm.initial_lambda", "lm.lambda_up",
      "lm.lambda_down", "lm.step_tolerance_translation", "lm.step_tolerance_rotation_rad_per_m",
      "lm.min_relative_cost_change",
      "plane_balance.exponent", "plane_balance.normal_bin_deg", "plane_balance.offset_bin_m",
      "plane_balance.planar_ratio",
      "cell_sizes_m", "min_associations", "max_scene_surfels", "point_sigma_m", "geometric_information",
      "information_normal_ratio", "information_max_normal_angle_deg"};
  EXPECT_EQ(v.names, expected);
}
}  // namespace
}  // namespace georeg::surfel
