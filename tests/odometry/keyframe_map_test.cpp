#include "georeg/odometry/keyframe_map.h"

#include <gtest/gtest.h>

#include <cmath>

namespace georeg::odometry {
namespace {

Eigen::Isometry3d pose(double x, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, 0.0, 0.0);
  return T;
}

// A 4 m x 4 m floor patch with 5 cm spacing (body frame).
std::vector<Eigen::Vector3f> floor_points() {
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < 80; ++i)
    for (int j = 0; j < 80; ++j) p.emplace_back(-2.0f + 0.05f * i, -2.0f + 0.05f * j, -3.0f);
  return p;
}

TEST(KeyframeMap, ThresholdsOnTranslationAndRotation) {
  KeyframeConfig c;
  c.min_translation_m = 1.0;
  c.min_rotation_deg = 5.0;
  EXPECT_FALSE(is_new_keyframe(pose(0, 0), pose(0.99, 4.9), c));
  EXPECT_TRUE(is_new_keyframe(pose(0, 0), pose(1.0, 0), c));
  EXPECT_TRUE(is_new_keyframe(pose(0, 0), pose(0, 5.001), c));
  EXPECT_TRUE(is_new_keyframe(pose(3, 90), pose(3, 84.9), c));
  c.min_translation_m = 2.0;
  EXPECT_FALSE(is_new_keyframe(pose(0, 0), pose(1.5, 0), c));
}

TEST(KeyframeMap, DefaultsIgnoreAHoverYawButNotALongerMove) {
  // A 360-degree sensor sees the same scene after an in-place yaw: a turn of
  // up to 30 deg is no keyframe, and neither is less than 5 m of flight.
  const KeyframeConfig d;
  EXPECT_FALSE(is_new_keyframe(pose(0, 0), pose(0, 29.9), d));
  EXPECT_FALSE(is_new_keyframe(pose(0, 0), pose(4.99, 0), d));
  EXPECT_TRUE(is_new_keyframe(pose(0, 0), pose(0, 30.1), d));
  EXPECT_TRUE(is_new_keyframe(pose(0, 0), pose(5.0, 0), d));
}

TEST(KeyframeMap, WindowHoldsTheLastKeyframesAndRebuilds) {
  KeyframeConfig c;
  c.window = 3;
  c.slack = 2;
  KeyframeMap m(c);
  const auto pts = floor_points();
  for (int k = 0; k < 5; ++k) {
    Keyframe kf;
    kf.scan_index = static_cast<std::size_t>(10 * k);
    kf.T_odom_body = pose(4.0 * k, 0);
    kf.points_body = pts;
    EXPECT_EQ(m.add(kf), static_cast<std::size_t>(k));
  }
  EXPECT_EQ(m.keyframes().size(), 5u);  // window + slack, incrementally
  EXPECT_EQ(m.rebuilds(), 0u);
  Keyframe kf;
  kf.T_odom_body = pose(20.0, 0);
  kf.points_body = pts;
  m.add(kf);
  ASSERT_EQ(m.keyframes().size(), 3u);  // rebuilt from the last K
  EXPECT_EQ(m.keyframes().front().id, 3u);
  EXPECT_EQ(m.rebuilds(), 1u);
  EXPECT_FALSE(m.map().dirty());
  // The map covers only x in [12 - 2, 20 + 2]: the old keyframe at x = 0 is gone.
  const std::size_t fine = m.map().num_levels() - 1;
  EXPECT_EQ(m.map().find(fine, m.map().cell_of(fine, Eigen::Vector3d(0.1, 0.1, -3.0))), -1);
  EXPECT_GE(m.map().find(fine, m.map().cell_of(fine, Eigen::Vector3d(16.1, 0.1, -3.0))), 0);
  EXPECT_GE(m.map().find(fine, m.map().cell_of(fine, Eigen::Vector3d(20.1, 0.1, -3.0))), 0);
}

TEST(KeyframeMap, ZeroSlackIsAnExactWindow) {
  KeyframeConfig c;
  c.window = 2;
  c.slack = 0;
  KeyframeMap m(c);
  for (int k = 0; k < 4; ++k) {
    Keyframe kf;
    kf.T_odom_body = pose(5.0 * k, 0);
    kf.points_body = floor_points();
    m.add(kf);
    EXPECT_LE(m.keyframes().size(), 2u);
  }
  EXPECT_EQ(m.keyframes().back().id, 3u);
}

}  // namespace
}  // namespace georeg::odometry
