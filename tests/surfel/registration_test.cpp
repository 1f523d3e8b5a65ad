// Registration of one pose: known-offset recovery, degenerate scenes, bad input.
#include "georeg/surfel/registration.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <random>

#include "surfel/synthetic_scene.h"

namespace georeg::surfel {
namespace {

using testing::city_block;
using testing::make_pose;
using testing::Rect;
using testing::rotation_error_deg;
using testing::sample;

SurfelMap build(const std::vector<Eigen::Vector3d>& pts, const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity(),
                SurfelMapConfig cfg = {}) {
  SurfelMap m(cfg);
  m.add(pts, T);
  m.finalize();
  return m;
}

// Model sampled exactly on the planes; scene = another noisy sample, seen
// from a frame displaced by T_true (points_scene = T_true⁻¹ · p).
struct Fixture {
  Eigen::Isometry3d T_true;
  SurfelMap model, scene;
};
Fixture make_fixture(const std::vector<Rect>& rects, const Eigen::Isometry3d& T_true, double clutter = 0.0,
                     const std::vector<Rect>* scene_rects = nullptr) {
  auto model_pts = sample(rects, 40.0, 0.0, 1);
  auto scene_pts = sample(scene_rects ? *scene_rects : rects, 25.0, 0.01, 2);
  if (clutter > 0.0) {  // random points not in the model ("trees, cars")
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-18.0, 18.0), H(0.0, 6.0);
    const auto n = static_cast<std::size_t>(clutter * static_cast<double>(scene_pts.size()));
    for (std::size_t i = 0; i < n; ++i) scene_pts.emplace_back(U(rng), U(rng), H(rng));
  }
  return {T_true, build(model_pts), build(scene_pts, T_true.inverse())};
}

void expect_recovered(const RegistrationResult& r, const Eigen::Isometry3d& T_true, double tol_m,
                      double tol_deg) {
  EXPECT_TRUE(r.converged);
  EXPECT_LT((r.T_model_scene.translation() - T_true.translation()).norm(), tol_m);
  EXPECT_LT(rotation_error_deg(r.T_model_scene, T_true), tol_deg);
}

TEST(Registration, SoftAssociationRecoversKnownOffset) {
  const auto T_true = make_pose({0.4, -0.3, 0.2}, 1.0, -1.5, 3.0);  // 0.54 m, ~3.5°
  const Fixture f = make_fixture(city_block(), T_true);
  const auto r = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity());
  expect_recovered(r, T_true, 0.01, 0.05);
  ASSERT_EQ(r.levels.size(), 4u);
  for (const auto& l : r.levels) EXPECT_GT(l.associations, 20u) << l.cell_size_m;
  EXPECT_GT(r.num_associations, 100u);
  EXPECT_LT(translational_condition_number(r.information), 100.0);
}

TEST(Registration, PlaneWeightingRecoversKnownOffsetWithRankOneWeights) {
  const auto T_true = make_pose({0.4, -0.3, 0.2}, 1.0, -1.5, 3.0);
  const Fixture f = make_fixture(city_block(), T_true);
  RegistrationConfig cfg;
  cfg.association.plane_ratio = 0.1;
  const auto r = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), cfg);
  expect_recovered(r, T_true, 0.01, 0.05);
  // At the optimum, a pair with a planar model surfel weighs only the normal
  // distance: W = n nᵀ / (nᵀ C n) has rank one and ignores in-plane offsets.
  const std::size_t fine = f.model.num_levels() - 1;
  const auto assoc = associate(f.scene.surfels(fine), f.model, fine, r.T_model_scene, cfg.association);
  std::size_t planar = 0;
  for (const auto& a : assoc) {
    const Surfel& m = f.model.surfels(fine)[a.model];
    if (!(m.eigenvalues(0) <= 0.1 * m.eigenvalues(1))) continue;
    ++planar;
    const Eigen::Vector3d t = m.normal.unitOrthogonal();
    EXPECT_NEAR((a.W * t).norm(), 0.0, 1e-9 * a.W.norm());
    EXPECT_GT(m.normal.dot(a.W * m.normal), 0.0);
  }
  EXPECT_GT(planar, 100u);
}

TEST(Registration, HardAssociationRecoversKnownOffset) {
  const auto T_true = make_pose({-0.5, 0.1, -0.1}, -0.5, 0.5, -3.0);
  const Fixture f = make_fixture(city_block(), T_true);
  RegistrationConfig cfg;
  cfg.association.type = AssociationType::kHard;
  const auto r = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), cfg);
  expect_recovered(r, T_true, 0.01, 0.05);
}

TEST(Registration, SceneSubsampleRecoversKnownOffsetWithTheFullInformation) {
  const auto T_true = make_pose({-0.5, 0.1, -0.1}, -0.5, 0.5, -3.0);
  const Fixture f = make_fixture(city_block(), T_true);
  RegistrationConfig cfg;
  cfg.association.type = AssociationType::kHard;
  const auto full = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), cfg);
  std::size_t finest = 0;
  for (std::size_t l = 0; l < f.scene.num_levels(); ++l) finest = std::max(finest, f.scene.surfels(l).size());
  cfg.max_scene_surfels = static_cast<int>(finest / 4);
  ASSERT_GT(cfg.max_scene_surfels, 20);
  const auto sub = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), cfg);
  expect_recovered(sub, T_true, 0.01, 0.05);
  bool subsampled = false;
  for (const auto& l : sub.levels) {
    EXPECT_LE(l.scene_surfels, finest);
    subsampled |= l.scene_surfels == static_cast<std::size_t>(cfg.max_scene_surfels);
  }
  EXPECT_TRUE(subsampled);
  // The information comes from every scene surfel: as large as the full registration's.
  const double ratio = sub.information.trace() / full.information.trace();
  EXPECT_GT(ratio, 0.9);
  EXPECT_LT(ratio, 1.1);
}

TEST(Registration, PointsToSurfelsRecoversKnownOffset) {
  const auto T_true = make_pose({0.3, 0.3, -0.2}, 0.5, 1.0, 2.0);
  const SurfelMap model = build(sample(city_block(), 40.0, 0.0, 1));
  // Scene: raw points (thinned), in the displaced frame.
  std::vector<Eigen::Vector3f> pts;
  const auto scene_pts = sample(city_block(), 4.0, 0.01, 4);
  for (const auto& p : scene_pts) pts.push_back((T_true.inverse() * p).cast<float>());
  pts.push_back(Eigen::Vector3f(std::nanf(""), 0.f, 0.f));  // skipped
  const auto r = register_points_to_surfels(model, pts, Eigen::Isometry3d::Identity());
  expect_recovered(r, T_true, 0.01, 0.05);
  EXPECT_LT(translational_condition_number(r.information), 100.0);
}

TEST(Registration, RobustToClutterThatIsNotInTheModel) {
  const auto T_true = make_pose({0.3, -0.4, 0.1}, 0.0, 0.0, 2.0);
  const Fixture f = make_fixture(city_block(), T_true, /*clutter=*/0.3);
  const auto r = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity());
  expect_recovered(r, T_true, 0.02, 0.1);
}

// Two facades facing +x, the larger one 0.2 m off its model plane, the other
// 0.1 m the other way (world ≠ model, [P] III-A's coarse LoD2): the
// area-weighted least-squares pose is x = (2·(−0.2) + 1·0.1) / 3 = −0.1 m. With
// the model's own accuracy in the pair covariance (model_sigma_m) the kernel
// keeps both facades and the pose lands near that mean; without it a 0.1 m
// facade error is ~5σ of the surfels' thickness and the Cauchy kernel follows
// the larger facade alone.
TEST(Registration, ModelAccuracyAveragesFacadesThatAreOffTheirModelPlanes) {
  const auto facades = [](double dx_big, double dx_small) {
    return std::vector<Rect>{
        {{-20, -20, 0}, {40, 0, 0}, {0, 40, 0}},                    // ground
        {{dx_big, -10, 0}, {0, 20, 0}, {0, 0, 8}},                  // facade 1 (160 m², normal x)
        {{15 + dx_small, -5, 0}, {0, 10, 0}, {0, 0, 8}},            // facade 2 (80 m², normal x)
        {{-20, -15, 0}, {40, 0, 0}, {0, 0, 8}},                     // walls fixing y
        {{-20, 15, 0}, {40, 0, 0}, {0, 0, 8}}};
  };
  const auto model_rects = facades(0.0, 0.0), scene_rects = facades(0.2, -0.1);
  const Fixture f = make_fixture(model_rects, Eigen::Isometry3d::Identity(), 0.0, &scene_rects);
  const auto registered = [&f](const RegistrationConfig& c) {
    RegistrationResult r = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), c);
    EXPECT_TRUE(r.converged);
    return r;
  };
  RegistrationConfig cfg;
  const auto plain = registered(cfg);
  cfg.association.model_sigma_m = 0.2;
  const auto with_accuracy = registered(cfg);
  const double x_plain = plain.T_model_scene.translation().x();
  const double x_mean = with_accuracy.T_model_scene.translation().x();
  EXPECT_NEAR(x_mean, -0.1, 0.03);
  EXPECT_LT(x_plain, -0.16);  // the larger facade's −0.2 m
  // y is not what this test measures: the facades' offsets are along x; the
  // flatter cost leaves y a few centimetres loose (GCC within 0.01 m, clang −0.022 m).
  EXPECT_NEAR(with_accuracy.T_model_scene.translation().y(), 0.0, 0.08);
  // Point-to-plane weights, then plane balancing (alpha = 1): both facades
  // count the same whatever their area, so the pose is their plain mean,
  // (−0.2 + 0.1) / 2 = −0.05 m instead of the area-weighted −0.1 m; the
  // information matrix is that of the pairs as associated (same scale).
  cfg.association.plane_ratio = 0.1;
  const auto unbalanced = registered(cfg);
  cfg.plane_balance.exponent = 1.0;
  const auto balanced = registered(cfg);
  const double x_unbalanced = unbalanced.T_model_scene.translation().x();
  const double x_balanced = balanced.T_model_scene.translation().x();
  EXPECT_NEAR(x_unbalanced, -0.1, 0.03);
  EXPECT_NEAR(x_balanced, -0.05, 0.025);
  EXPECT_LT(std::abs(x_balanced + 0.05), std::abs(x_unbalanced + 0.05) - 0.01);
  EXPECT_NEAR(balanced.T_model_scene.translation().y(), 0.0, 0.08);  // GCC 0.025, clang 0.051 m
  EXPECT_NEAR(balanced.information.trace() / unbalanced.information.trace(), 1.0, 0.05);
}

TEST(Registration, IsDeterministic) {
  const auto T_true = make_pose({0.2, -0.1, 0.1}, 0.5, 0.0, -2.0);
  const Fixture f = make_fixture(city_block(12.0), T_true);
  const auto a = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity());
  const auto b = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity());
  EXPECT_EQ(a.T_model_scene.matrix(), b.T_model_scene.matrix());
  EXPECT_EQ(a.information, b.information);
  EXPECT_EQ(a.iterations, b.iterations);
}

// Single plane (ground): only z, roll and pitch are observable. As for a
// UAV local map inside a model tile, the scene sees part of the model plane.
TEST(Registration, SinglePlaneHasADegenerateTranslationalBlock) {
  const std::vector<Rect> plane = {{Eigen::Vector3d(-20, -20, 0), Eigen::Vector3d(40, 0, 0),
                                    Eigen::Vector3d(0, 40, 0)}};
  const std::vector<Rect> seen = {{Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(20, 0, 0),
                                   Eigen::Vector3d(0, 20, 0)}};
  const auto T_true = make_pose({0.0, 0.0, 0.3}, 1.0, -1.0, 0.0);
  const Fixture f = make_fixture(plane, T_true, 0.0, &seen);
  const auto r = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity());
  // The observable part is recovered: height and tilt.
  const Eigen::Vector3d z_est = r.T_model_scene.linear().col(2), z_true = T_true.linear().col(2);
  EXPECT_LT(std::acos(std::min(1.0, z_est.dot(z_true))) * 180 / M_PI, 0.05);
  EXPECT_NEAR(r.T_model_scene.translation().z(), T_true.translation().z(), 0.01);
  // κ of the translational block is huge; x, y carry (almost) no information.
  const double kappa = translational_condition_number(r.information);
  EXPECT_GT(kappa, 1e6);
  // Map-frame axes: S_map = R S Rᵀ (the information is in the scene frame).
  const Eigen::Matrix3d R = r.T_model_scene.linear();
  const Eigen::Matrix3d S = R * translational_information(r.information) * R.transpose();
  EXPECT_GT(S(2, 2), 1e6 * std::max(S(0, 0), S(1, 1)));
  // With the plain D2D Hessian the in-plane directions look constrained by
  // the grid (finite κ): that is why the geometric information is the default.
  RegistrationConfig plain;
  plain.geometric_information = false;
  const auto rp = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), plain);
  EXPECT_LT(translational_condition_number(rp.information), 1e4);
}

// Corridor: two parallel walls + floor; the direction along the corridor is unconstrained.
TEST(Registration, CorridorLeavesTheAlongCorridorDirectionUnconstrained) {
  const Eigen::Vector3d along = Eigen::Vector3d(std::cos(0.4), std::sin(0.4), 0.0);  // corridor axis
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(along);
  auto corridor = [&](double half_length) {
    const Eigen::Vector3d o = -half_length * along, l = 2 * half_length * along, h(0, 0, 5);
    return std::vector<Rect>{{o - 3.0 * across, l, 6.0 * across},  // floor
                             {o - 3.0 * across, l, h},             // wall 1
                             {o + 3.0 * across, l, h}};            // wall 2
  };
  const auto model = corridor(25.0), seen = corridor(12.0);
  const auto T_true = make_pose(0.2 * across + Eigen::Vector3d(0, 0, 0.1), 0.0, 0.0, 1.0);
  const Fixture f = make_fixture(model, T_true, 0.0, &seen);
  const auto r = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity());
  // Across the corridor and height are recovered.
  const Eigen::Vector3d err = r.T_model_scene.translation() - T_true.translation();
  EXPECT_LT(std::abs(err.dot(across)), 0.01);
  EXPECT_LT(std::abs(err.z()), 0.01);
  // Degenerate: κ is far (two orders) beyond any slippage threshold a
  // well-constrained scene comes near (κ ~ 1–10 there, τ = 100 by default);
  // its exact size is rounding noise (1e5 with clang, 1e6+ with GCC).
  EXPECT_GT(translational_condition_number(r.information), 1e4);
  // The weakest translational direction (in the scene frame) is the corridor axis.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(translational_information(r.information));
  const Eigen::Vector3d weakest_map = r.T_model_scene.linear() * es.eigenvectors().col(0);
  EXPECT_GT(std::abs(weakest_map.dot(along)), 0.999);
  EXPECT_GT(es.eigenvalues()(1), 1e4 * std::max(es.eigenvalues()(0), 1e-300));
  // The other two are well conditioned among themselves.
  EXPECT_LT(es.eigenvalues()(2) / es.eigenvalues()(1), 100.0);
}

TEST(Registration, EmptyOrDisjointMapsGiveANonConvergedResultNotACrash) {
  const SurfelMap empty = build({});
  const SurfelMap full = build(sample(city_block(10.0), 10.0, 0.0, 1));
  const Eigen::Isometry3d T0 = make_pose({1, 2, 3}, 0, 0, 10);
  for (const bool empty_scene : {true, false}) {
    const auto r = empty_scene ? register_surfels(full, empty, T0) : register_surfels(empty, full, T0);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(r.num_associations, 0u);
    EXPECT_TRUE(r.T_model_scene.isApprox(T0));
    EXPECT_EQ(r.information, Matrix6d::Zero());
    EXPECT_EQ(translational_condition_number(r.information), std::numeric_limits<double>::infinity());
  }
  // Scene 1 km away: no associations at any level.
  const auto far = register_surfels(full, full, make_pose({1000, 0, 0}, 0, 0, 0));
  EXPECT_FALSE(far.converged);
  for (const auto& l : far.levels) EXPECT_TRUE(l.skipped);
  // No shared level.
  SurfelMapConfig other;
  other.cell_sizes_m = {3.0};
  SurfelMap odd(other);
  odd.add(sample(city_block(10.0), 10.0, 0.0, 2), Eigen::Isometry3d::Identity());
  odd.finalize();
  const auto none = register_surfels(full, odd, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(none.levels.empty());
  EXPECT_FALSE(none.converged);
  // Points-to-surfels with only NaN points.
  const auto nan = register_points_to_surfels(full, {Eigen::Vector3f(std::nanf(""), 0, 0)}, T0);
  EXPECT_FALSE(nan.converged);
}

TEST(Registration, UnfinalizedMapsAreRefused) {
  SurfelMap model = build(sample(city_block(10.0), 10.0, 0.0, 1));
  SurfelMap scene = model;
  scene.add(Eigen::Vector3d(0, 0, 0));
  EXPECT_THROW(register_surfels(model, scene, Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_THROW(register_surfels(scene, model, Eigen::Isometry3d::Identity()), std::invalid_argument);
}

TEST(Registration, ConditionNumberHelpers) {
  // Diagonal H: κ = ratio of the translational entries; coupling through the
  // rotation block lowers the marginal (Schur complement) information.
  Matrix6d H = Matrix6d::Zero();
  H.diagonal() << 100, 10, 1, 5, 5, 5;
  EXPECT_NEAR(translational_condition_number(H), 100.0, 1e-9);
  H(0, 3) = H(3, 0) = 20.0;  // x coupled with roll: S_xx = 100 − 20²/5 = 20
  EXPECT_NEAR(translational_information(H)(0, 0), 20.0, 1e-9);
  EXPECT_NEAR(translational_condition_number(H), 20.0, 1e-9);
  EXPECT_TRUE((registration_covariance(H) * H).isApprox(Matrix6d::Identity(), 1e-9));
  H(2, 2) = 0.0;
  EXPECT_EQ(translational_condition_number(H), std::numeric_limits<double>::infinity());
}
TEST(Registration, InformationOnRequestEqualsTheRegistrationsOwn) {
  // A search registers many hypotheses without their information and asks for
  // the kept one's: registration_information at the final pose must be what
  // register_surfels reports for a subsampled registration.
  const auto T_true = make_pose({0.4, -0.3, 0.1}, 0.3, -0.2, 2.0);
  const Fixture f = make_fixture(city_block(), T_true);
  RegistrationConfig cfg;
  cfg.association.type = AssociationType::kHard;
  std::size_t finest = 0;
  for (std::size_t l = 0; l < f.scene.num_levels(); ++l) finest = std::max(finest, f.scene.surfels(l).size());
  cfg.max_scene_surfels = static_cast<int>(finest / 3);
  const auto with = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), cfg);
  const auto without = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), cfg, Information::kSkip);
  EXPECT_EQ(without.T_model_scene.matrix(), with.T_model_scene.matrix());
  EXPECT_EQ(without.information, Matrix6d::Zero());
  ASSERT_GT(with.information.trace(), 0.0);
  const Matrix6d asked = registration_information(f.model, f.scene, with.T_model_scene, cfg);
  EXPECT_TRUE(asked.isApprox(with.information, 1e-12));
  // Same with the D2D Hessian as information.
  cfg.geometric_information = false;
  const auto h = register_surfels(f.model, f.scene, Eigen::Isometry3d::Identity(), cfg);
  EXPECT_TRUE(registration_information(f.model, f.scene, h.T_model_scene, cfg).isApprox(h.information, 1e-12));
  // No shared level: zero.
  cfg.cell_sizes_m = {3.3};
  EXPECT_EQ(registration_information(f.model, f.scene, h.T_model_scene, cfg), Matrix6d::Zero());
}

}  // namespace
}  // namespace georeg::surfel
