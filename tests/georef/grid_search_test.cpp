#include "georeg/georef/grid_search.h"
#include "georeg/georef/refine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synthetic_scene.h"

using namespace georeg;
using Eigen::Vector3d;
using georeg::test::Box;
using georeg::test::Scene;
using georeg::test::cast_scan;
using georeg::test::rasterize;

namespace {

struct Fixture {
  surfel::SurfelMap model{surfel::SurfelMapConfig{}};
  surfel::SurfelMap local{surfel::SurfelMapConfig{}};
  model::HeightMap hmap;
  georef::LocalMapInput input;
  Eigen::Isometry3d T_map_local_true = Eigen::Isometry3d::Identity();
};

// The model is `s` (or `model_scene`: a model whose walls are off the world's).
void build(const Scene& s, Fixture& f, const Eigen::Vector3d& init_error, const Scene* model_scene = nullptr) {
  const Scene& m = model_scene ? *model_scene : s;
  for (const auto& p : m.samples(0.15)) f.model.add(p);
  f.model.finalize();
  f.hmap = rasterize(m);
  // Local frame: rotated by 20 deg and shifted (like an odometry frame).
  f.T_map_local_true.linear() = georef::rot_z(20.0 * M_PI / 180.0);
  f.T_map_local_true.translation() = Vector3d(3.0, -2.0, 0.5);
  const Eigen::Isometry3d T_local_map = f.T_map_local_true.inverse();
  std::mt19937 rng(42);
  for (const Vector3d& o_map : {Vector3d(-4, 0, 6), Vector3d(0, 1, 6), Vector3d(4, 0, 6)}) {
    const auto pts = cast_scan(s, o_map, rng);
    georef::ScanRays scan;
    scan.origin = T_local_map * o_map;
    std::vector<Eigen::Vector3f> local_pts;
    for (const auto& p : pts) local_pts.push_back((T_local_map * p).cast<float>());
    for (const auto& p : local_pts) f.local.add(p.cast<double>());
    scan.points = georef::voxel_filter(local_pts, 0.5);
    f.input.scans.push_back(scan);
  }
  f.local.finalize();
  f.input.surfels = &f.local;
  f.input.center_local = T_local_map * Vector3d(0, 0, 6);
  f.input.T_map_local_init = georef::apply_offset(f.T_map_local_true, f.input.center_local, init_error);
}

}  // namespace

TEST(GridOffsets, OffsetToIsTheInverseOfApplyOffset) {
  Eigen::Isometry3d T_init = Eigen::Isometry3d::Identity();
  T_init.linear() = georef::rot_z(0.7);
  T_init.translation() = Vector3d(10.0, -4.0, 2.0);
  Eigen::Isometry3d T_target = Eigen::Isometry3d::Identity();
  T_target.linear() = georef::rot_z(0.7 - 0.2);
  T_target.translation() = Vector3d(-3.0, 12.0, 2.0);
  const Vector3d c(5.0, 1.0, 3.0);
  const Vector3d off = georef::offset_to(T_init, c, T_target);
  EXPECT_NEAR(off.z(), -0.2, 1e-12);
  const Eigen::Isometry3d back = georef::apply_offset(T_init, c, off);
  EXPECT_LT((back.translation() - T_target.translation()).norm(), 1e-9);
  EXPECT_LT((back.linear() - T_target.linear()).norm(), 1e-12);
}

TEST(GridOffsets, SquareGridInsideRadius) {
  georef::GridSearchConfig c;
  c.radius_m = 8.0;
  c.step_m = 4.0;
  const auto o = georef::grid_offsets(c, false);
  // Points of the 4 m grid with |d| <= 8: (0,0), 4 axis at 4, 4 axis at 8, 4 diagonals at 5.66.
  EXPECT_EQ(o.size(), 13u);
  EXPECT_EQ(o.front(), Vector3d::Zero());
  c.step_m = 2.0;
  EXPECT_EQ(georef::grid_offsets(c, false).size(), 49u);
  c.yaw_step_deg = 90.0;
  c.yaw_range_deg = 180.0;
  EXPECT_EQ(georef::grid_offsets(c, true).size(), 4u * 49u);
}

TEST(GridSearch, RecoversLargeHorizontalOffsetAndAccepts) {
  Scene s;
  s.boxes = {{8, 16, -10, 4, 10}, {-18, -9, 5, 15, 14}, {-6, 2, -20, -12, 7}};
  Fixture f;
  build(s, f, Vector3d(6.5, -5.0, 0.0));  // beyond the registration basin, inside R = 8 m
  const auto r = georef::refine_local_map(f.model, f.hmap, f.input, {}, {}, {});
  std::printf("kappa local %.1f model %.1f s_W %.3f unique %zu of %zu: %s\n", r.kappa_local, r.kappa_model,
              r.score, r.n_unique, r.n_hypotheses, r.reason.c_str());
  for (std::size_t i = 0; i < std::min<std::size_t>(4, r.hypotheses.size()); ++i) {
    const auto& h = r.hypotheses[i];
    std::printf("  hyp %zu: s_W %.3f err %.3f m rot %.2f deg cost %.1f conv %d it %d\n", i, h.plausibility.s_W,
                (h.registration.T_model_scene * f.input.center_local - f.T_map_local_true * f.input.center_local).norm(),
                Eigen::AngleAxisd(h.registration.T_model_scene.linear().transpose() * f.T_map_local_true.linear()).angle() * 57.3,
                h.registration.final_cost, int(h.registration.converged), h.registration.iterations);
  }
  ASSERT_TRUE(r.accepted) << r.reason;
  // Position error at the local map's centre (the body position at t_ref).
  const Vector3d c = f.input.center_local;
  // The grid search must land in the right basin; the final precision is the
  // registration's (tests/surfel) on this sparse ray-marched toy scan.
  EXPECT_LT((r.T_ref * c - f.T_map_local_true * c).norm(), 0.25);
  EXPECT_LT(Eigen::AngleAxisd(r.T_ref.linear().transpose() * f.T_map_local_true.linear()).angle(),
            2.0 * M_PI / 180.0);
  EXPECT_GT(r.score, 0.85);
  // Every other distinct minimum is metres away and scores clearly lower.
  ASSERT_GT(r.hypotheses.size(), 1u);
  EXPECT_LT(r.hypotheses[1].plausibility.s_W, r.score - 0.05);
  EXPECT_GT(r.n_hypotheses, r.n_unique);  // merging happened
  // The plain registration from the initial guess alone does not get there.
  const auto direct = surfel::register_surfels(f.model, f.local, f.input.T_map_local_init, {});
  EXPECT_GT((direct.T_model_scene.translation() - f.T_map_local_true.translation()).norm(), 0.5);
}

TEST(GridSearch, CorridorIsRejectedBySlippage) {
  Scene s;
  s.corridor = true;
  Fixture f;
  build(s, f, Vector3d(1.0, 0.5, 0.0));
  const auto r = georef::refine_local_map(f.model, f.hmap, f.input, {}, {}, {});
  std::printf("kappa local %.1f model %.1f s_W %.3f unique %zu of %zu: %s\n", r.kappa_local, r.kappa_model,
              r.score, r.n_unique, r.n_hypotheses, r.reason.c_str());
  EXPECT_FALSE(r.accepted);
  EXPECT_GT(std::max(r.kappa_local, r.kappa_model), georef::AcceptanceConfig{}.tau);
  EXPECT_NE(r.reason.find("slippage"), std::string::npos) << r.reason;
}

TEST(GridSearch, GroundOnlyIsRejected) {
  Scene s;
  Fixture f;
  build(s, f, Vector3d(1.0, 0.5, 0.0));
  const auto r = georef::refine_local_map(f.model, f.hmap, f.input, {}, {}, {});
  std::printf("kappa local %.1f model %.1f s_W %.3f unique %zu of %zu: %s\n", r.kappa_local, r.kappa_model,
              r.score, r.n_unique, r.n_hypotheses, r.reason.c_str());
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("slippage"), std::string::npos) << r.reason;
}

TEST(GridSearch, EmptyLocalMapAndMapOutsideModelGiveReasons) {
  Fixture f;
  Scene s;
  s.boxes = {{8, 16, -10, 4, 10}};
  for (const auto& p : s.samples(0.3)) f.model.add(p);
  f.model.finalize();
  f.hmap = rasterize(s);
  georef::LocalMapInput empty;
  empty.surfels = &f.local;
  auto r = georef::refine_local_map(f.model, f.hmap, empty, {}, {}, {});
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("empty"), std::string::npos);
  // A local map 1 km away from the model.
  for (const auto& p : s.samples(0.3)) f.local.add(p + Vector3d(1000, 0, 0));
  f.local.finalize();
  georef::LocalMapInput far;
  far.surfels = &f.local;
  r = georef::refine_local_map(f.model, f.hmap, far, {}, {}, {});
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("outside"), std::string::npos) << r.reason;
}

TEST(GridSearch, RankingOnASubsampleKeepsTheBestOfTheFullScores) {
  Scene s;
  s.boxes = {{8, 16, -10, 4, 10}, {-18, -9, 5, 15, 14}, {-6, 2, -20, -12, 7}};
  Fixture f;
  build(s, f, Vector3d(6.5, -5.0, 0.0));
  georef::GridSearchConfig all_points;
  all_points.rank_point_stride = 1;
  const auto full = georef::refine_local_map(f.model, f.hmap, f.input, all_points, {}, {});
  georef::GridSearchConfig ranked;
  ranked.rank_point_stride = 8;
  const auto r = georef::refine_local_map(f.model, f.hmap, f.input, ranked, {}, {});
  ASSERT_GT(r.hypotheses.size(), 1u);
  // The same winner, with its score on all points; the rest ranked on an eighth.
  EXPECT_EQ(r.accepted, full.accepted);
  EXPECT_TRUE(r.T_ref.isApprox(full.T_ref, 1e-12));
  EXPECT_EQ(r.score, full.score);
  EXPECT_TRUE(r.hypotheses.front().fully_scored);
  EXPECT_EQ(r.hypotheses.front().plausibility.points, full.hypotheses.front().plausibility.points);
  std::size_t ranked_only = 0;
  for (const auto& h : r.hypotheses) {
    if (h.fully_scored) continue;
    ++ranked_only;
    EXPECT_LT(h.plausibility.s_W, r.score);
    EXPECT_LT(h.plausibility.points, r.hypotheses.front().plausibility.points / 4);
  }
  EXPECT_GT(ranked_only, 0u);
  // The information matrix is the kept hypothesis' (the others skip it).
  EXPECT_GT(r.information.trace(), 0.0);
  EXPECT_TRUE(r.information.isApprox(full.information, 1e-9));
  for (std::size_t i = 1; i < r.hypotheses.size(); ++i) EXPECT_EQ(r.hypotheses[i].registration.information.trace(), 0.0);
}

// The polish of the kept minimum (GridSearchConfig::polish_plane_balance)
// moves only T_ref: s_W, both κ and the information are the minimum's, so
// the acceptance is decided at the minimum; with the polish off T_ref is the minimum.
TEST(GridSearch, PolishMovesOnlyTheReportedPoseNotTheAcceptance) {
  Scene s, model;
  s.boxes = {{8, 16, -10, 4, 10}, {-18, -9, 5, 15, 14}, {-6, 2, -20, -12, 7}};
  // The model's buildings 0.1–0.3 m off the world's (LoD2), so the polish has something to average.
  model.boxes = {{8.3, 16.3, -10.1, 3.9, 10}, {-18.2, -9.2, 5.1, 15.1, 14}, {-5.9, 2.1, -19.8, -11.8, 7}};
  Fixture f;
  build(s, f, Vector3d(1.5, -1.0, 0.0), &model);
  georef::GridSearchConfig grid;
  ASSERT_GT(grid.polish_plane_balance, 0.0);
  const auto r = georef::refine_local_map(f.model, f.hmap, f.input, grid, {}, {});
  ASSERT_FALSE(r.hypotheses.empty());
  const Eigen::Isometry3d T_min = r.hypotheses.front().registration.T_model_scene;
  const georef::SlippageResult at_min =
      georef::slippage(f.model, f.local, T_min, grid.registration.association, georef::AcceptanceConfig{}.slippage);
  EXPECT_DOUBLE_EQ(r.kappa_local, at_min.kappa_local);
  EXPECT_DOUBLE_EQ(r.kappa_model, at_min.kappa_model);
  EXPECT_DOUBLE_EQ(r.score, r.hypotheses.front().plausibility.s_W);
  // T_ref is the polish of the minimum, within polish_max_shift_m of it.
  // The finest level the minimum's registration used (this sparse toy scan leaves 0.5 m with too few pairs).
  const std::vector<double> cells = surfel::SurfelMapConfig{}.cell_sizes_m;  // both maps have every level
  std::size_t level = 0;
  for (std::size_t li = 0; li < cells.size(); ++li)
    for (const auto& l : r.hypotheses.front().registration.levels)
      if (!l.skipped && l.cell_size_m == cells[li]) level = li;
  const Eigen::Isometry3d T_polished = georef::polish_pose(f.model, f.local, T_min, grid, cells, level);
  EXPECT_TRUE(r.T_ref.isApprox(T_polished, 1e-12));
  const double moved = (T_polished.translation() - T_min.translation()).norm();
  EXPECT_GT(moved, 1e-3);  // the polish does move the pose here
  EXPECT_LE(moved, grid.polish_max_shift_m);
  grid.polish_plane_balance = 0.0;
  const auto plain = georef::refine_local_map(f.model, f.hmap, f.input, grid, {}, {});
  ASSERT_FALSE(plain.hypotheses.empty());
  EXPECT_TRUE(plain.T_ref.isApprox(plain.hypotheses.front().registration.T_model_scene, 1e-12));
  EXPECT_EQ(plain.accepted, r.accepted);
  EXPECT_DOUBLE_EQ(plain.kappa_local, r.kappa_local);
}

// Why RefineConfig::tracked_tau is 200: a correct local map among a few small
// houses and much open ground — the NRW tile's suburbs — has κ above τ = 100
// because the ground's surfels outweigh the few walls in S, yet every
// direction is constrained and the pose is right; alone it is rejected (τ),
// agreeing with a tracked pose it is accepted (refine.cpp). A corridor (the
// test above) stays far above both.
TEST(GridSearch, FewSmallHousesAmongMuchGroundLieBetweenTauAndTrackedTau) {
  Scene s;
  s.boxes = {{7.0, 12.0, -12.0, -7.0, 4.0}, {-12.0, -7.0, 7.0, 12.0, 4.0}};  // 5 m x 5 m, 4 m high
  Fixture f;
  build(s, f, Vector3d(1.0, 0.5, 0.0));
  const auto r = georef::refine_local_map(f.model, f.hmap, f.input, {}, {}, {});
  std::printf("kappa local %.1f model %.1f s_W %.3f: %s\n", r.kappa_local, r.kappa_model, r.score, r.reason.c_str());
  const double kappa = std::max(r.kappa_local, r.kappa_model);
  EXPECT_GT(kappa, georef::AcceptanceConfig{}.tau);
  EXPECT_LT(kappa, georef::RefineConfig{}.tracked_tau);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("slippage"), std::string::npos) << r.reason;
  EXPECT_GT(r.score, georef::AcceptanceConfig{}.gamma);
  // As in RecoversLargeHorizontalOffsetAndAccepts: the right basin on this sparse toy scan.
  const Vector3d c = f.input.center_local;
  EXPECT_LT((r.T_ref * c - f.T_map_local_true * c).norm(), 0.25);
}

TEST(GridSearch, AFinerLevelThatMovesThePoseFarIsDropped) {
  georef::GridSearchConfig grid;  // max_level_shift_cells 2
  const std::vector<double> cells{4.0, 2.0, 1.0};
  const Eigen::Isometry3d T0 = Eigen::Isometry3d::Identity();
  surfel::RegistrationResult r;
  r.iterations = 3;
  r.T_model_scene.translation() = Vector3d(3.9, 0.0, 0.0);
  EXPECT_TRUE(georef::grid_search_level_kept(grid, cells, 2, T0, r));   // <= 2 x 2 m
  r.T_model_scene.translation() = Vector3d(0.0, 0.0, 4.1);
  EXPECT_FALSE(georef::grid_search_level_kept(grid, cells, 2, T0, r));  // > 2 x 2 m
  EXPECT_TRUE(georef::grid_search_level_kept(grid, cells, 0, T0, r));   // the coarsest may move anywhere
  grid.max_level_shift_cells = 0.0;
  EXPECT_TRUE(georef::grid_search_level_kept(grid, cells, 2, T0, r));   // no limit
  r.iterations = 0;
  EXPECT_FALSE(georef::grid_search_level_kept(grid, cells, 2, T0, r));  // a skipped level never replaces
}
