#include <gtest/gtest.h>

#include "georeg/geometry/so3.h"

namespace georeg::geometry {
TEST(So3, ExpLogRoundTrip) {
  const Eigen::Vector3d phi(0.3, -0.2, 0.5);
  EXPECT_LT((so3::log(so3::exp(phi)) - phi).norm(), 1e-12);
}
}  // namespace georeg::geometry

#include <ceres/jet.h>
#include "georeg/geometry/b_spline.h"
namespace georeg::geometry {
TEST(So3, JetInstantiates) {
  using J = ceres::Jet<double, 7>;
  J k[4][7];
  for (int j = 0; j < 4; ++j)
    for (int c = 0; c < 7; ++c) k[j][c] = J(c == 3 ? 1.0 : 0.1 * j, c);
  const J* const knots[4] = {k[0], k[1], k[2], k[3]};
  const SE3<J> T = spline_pose(knots, J(0.3));
  const Vec3<J> w = spline_angular_velocity_body(knots, J(0.3), 0.1);
  const Vec3<J> a = spline_linear_acceleration_world(knots, J(0.3), 0.1);
  const Vec6<J> xi = T.log();
  EXPECT_TRUE(ceres::isfinite(xi[0]) && ceres::isfinite(w[0]) && ceres::isfinite(a[0]));
  const Mat6<J> Jl = se3::left_jacobian_inv(xi);
  EXPECT_TRUE(ceres::isfinite(Jl(0, 0)));
}
}  // namespace georeg::geometry
