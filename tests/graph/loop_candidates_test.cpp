// Loop candidates (time / space neighbours) and the [P] III-E 5 % gate.
#include <gtest/gtest.h>

#include "georeg/graph/loop_candidates.h"

namespace georeg::graph {
namespace {

geometry::SE3d at(double x, double y) { return geometry::SE3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, y, 0)); }

TEST(LoopGateTest, FivePercentOfThePathLength) {
  LoopConfig c;  // gate_fraction 0.05
  const geometry::SE3d T_current = at(10.0, 0.0);
  // 100 m of path between the maps: limit 5 m.
  EXPECT_TRUE(loop_gate(at(14.9, 0.0), T_current, 100.0, c).pass);
  EXPECT_FALSE(loop_gate(at(15.1, 0.0), T_current, 100.0, c).pass);
  EXPECT_NEAR(loop_gate(at(13.0, 4.0), T_current, 100.0, c).distance_m, 5.0, 1e-9);
  EXPECT_NEAR(loop_gate(at(13.0, 4.0), T_current, 100.0, c).limit_m, 5.0, 1e-12);
  // Longer loops allow larger deviations ([P]: "errors accumulate over time").
  EXPECT_TRUE(loop_gate(at(15.1, 0.0), T_current, 200.0, c).pass);
  // The distance is measured in the frame of T_rel: a rotated T_rel changes the translational part.
  const geometry::SE3d rotated(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())),
                               Eigen::Vector3d(14.0, 0.0, 0.0));
  const double d = loop_gate(rotated, T_current, 100.0, c).distance_m;
  EXPECT_GT(d, 3.9);
  EXPECT_LT(d, 4.5);
  c.min_gate_m = 6.0;
  EXPECT_TRUE(loop_gate(at(15.5, 0.0), T_current, 100.0, c).pass);
}

std::vector<LocalMapNode> square_loop() {
  // Five local maps on a 40 m square flown once around: map 4 returns near map 0.
  std::vector<LocalMapNode> n;
  const double xs[] = {0, 40, 40, 0, 1};
  const double ys[] = {0, 0, 40, 40, 2};
  for (int i = 0; i < 5; ++i) {
    LocalMapNode m;
    m.t_ref = 10.0 * i;
    m.T_odom = at(xs[i] + 0.1 * i, ys[i]);  // drifting odometry
    if (i != 2) m.T_map_ref = at(xs[i], ys[i]);
    m.path_length_m = 40.0 * i;
    n.push_back(m);
  }
  return n;
}

TEST(LoopCandidatesTest, TimeAndSpatialNeighbours) {
  LoopConfig c;
  c.spatial_radius_m = 10.0;
  const auto nodes = square_loop();
  const auto cand = find_loop_candidates(nodes, c);
  // Time neighbours 0-1, 1-2, 2-3, 3-4 and the spatial pair 0-4.
  ASSERT_EQ(cand.size(), 5u);
  int spatial = 0;
  for (const auto& k : cand) {
    if (k.spatial) {
      ++spatial;
      EXPECT_EQ(k.from, 0u);
      EXPECT_EQ(k.to, 4u);
      EXPECT_LT((k.T_init.t - Eigen::Vector3d(1, 2, 0)).norm(), 1e-12);  // from the refined poses
    } else {
      EXPECT_EQ(k.to, k.from + 1);
    }
  }
  EXPECT_EQ(spatial, 1);
  c.time_neighbours = 2;
  EXPECT_EQ(find_loop_candidates(nodes, c).size(), 8u);  // 4 + 3 time pairs, + 0-4 spatial
}

TEST(LoopCandidatesTest, RelativeConstraintsPassTheGateOnly) {
  LoopConfig c;
  c.spatial_radius_m = 10.0;
  const auto nodes = square_loop();
  const auto cand = find_loop_candidates(nodes, c);
  // The "registration" returns the true relative pose, except for 1-2 which is 10 m off.
  const RegisterLocalMaps reg = [&](const LoopCandidate& k) -> std::optional<LocalMapRegistration> {
    if (k.from == 2 && k.to == 3) return std::nullopt;  // registration failed
    LocalMapRegistration r;
    const double xs[] = {0, 40, 40, 0, 1};
    const double ys[] = {0, 0, 40, 40, 2};
    r.T_rel = at(xs[k.to] - xs[k.from], ys[k.to] - ys[k.from]);
    if (k.from == 1 && k.to == 2) r.T_rel.t.x() += 10.0;
    return r;
  };
  LoopStats s;
  const auto rel = relative_constraints(nodes, cand, reg, c, &s);
  EXPECT_EQ(s.candidates, 5u);
  EXPECT_EQ(s.registered, 4u);
  EXPECT_EQ(s.gated_out, 1u);  // 10 m > 5 % of 40 m
  EXPECT_EQ(s.added, 3u);
  ASSERT_EQ(rel.size(), 3u);
  // Sorted by (from, to): 0-1, 0-4 (the loop), 3-4.
  EXPECT_DOUBLE_EQ(rel[1].t_from, 0.0);
  EXPECT_DOUBLE_EQ(rel[1].t_to, 40.0);
  EXPECT_LT((rel[1].T_rel.t - Eigen::Vector3d(1, 2, 0)).norm(), 1e-12);
}

}  // namespace
}  // namespace georeg::graph
