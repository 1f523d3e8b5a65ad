// Plane balancing: plane bins and the reweighting of pairs.
#include "georeg/surfel/plane_balance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace georeg::surfel {
namespace {

Surfel planar(const Eigen::Vector3d& mean, const Eigen::Vector3d& normal) {
  Surfel s;
  s.mean = mean;
  s.normal = normal.normalized();
  s.eigenvalues = Eigen::Vector3d(1e-4, 0.2, 0.3);
  return s;
}

TEST(PlaneBalance, OnePlaneOneBinWhateverTheNormalSignAndParallelPlanesApart) {
  const PlaneBalanceConfig c;
  // A wall x = 3 seen with both normal signs and small normal noise, anywhere on it.
  const long long a = plane_bin(planar({3.0, -4.0, 2.0}, {1.0, 0.0, 0.0}), c);
  EXPECT_GE(a, 0);
  EXPECT_EQ(plane_bin(planar({3.0, 7.0, 5.0}, {-1.0, 0.0, 0.0}), c), a);
  EXPECT_EQ(plane_bin(planar({3.0, 1.0, 1.0}, {1.0, -0.01, 0.005}), c), a);
  EXPECT_EQ(plane_bin(planar({3.0, 1.0, 1.0}, {-1.0, 0.01, -0.005}), c), a);
  // A parallel wall 2 m behind it, a perpendicular wall, the ground (both signs).
  EXPECT_NE(plane_bin(planar({5.0, 0.0, 2.0}, {1.0, 0.0, 0.0}), c), a);
  EXPECT_NE(plane_bin(planar({3.0, 0.0, 2.0}, {0.0, 1.0, 0.0}), c), a);
  const long long g = plane_bin(planar({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}), c);
  EXPECT_EQ(plane_bin(planar({9.0, -9.0, 0.0}, {0.0, 0.0, -1.0}), c), g);
  EXPECT_NE(g, a);
  // Not planar: no bin.
  Surfel blob = planar({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
  blob.eigenvalues = Eigen::Vector3d(0.1, 0.2, 0.3);
  EXPECT_EQ(plane_bin(blob, c), -1);
}

TEST(PlaneBalance, EveryPlaneGetsTheSameTotalWeightAndTheSumIsKept) {
  // Model: 3 planes (a large facade, a small facade, the ground) and a blob.
  std::vector<Surfel> model{planar({0, 0, 0}, {1, 0, 0}), planar({10, 0, 0}, {1, 0, 0}),
                            planar({0, 0, 0}, {0, 0, 1}), planar({0, 0, 0}, {0, 0, 1})};
  model[3].eigenvalues = Eigen::Vector3d(0.1, 0.2, 0.3);
  std::vector<Association> assoc;
  const std::map<std::uint32_t, int> pairs_of{{0, 300}, {1, 50}, {2, 150}, {3, 40}};
  for (const auto& [m, n] : pairs_of)
    for (int i = 0; i < n; ++i) assoc.push_back({static_cast<std::uint32_t>(assoc.size()), m, 1.0, Eigen::Matrix3d::Identity()});
  PlaneBalanceConfig c;
  auto off = assoc;
  balance_planes(off, model, c);  // alpha = 0: unchanged
  for (const auto& a : off) EXPECT_EQ(a.weight, 1.0);
  c.exponent = 1.0;
  auto bal = assoc;
  balance_planes(bal, model, c);
  std::map<std::uint32_t, double> sum;
  double planar_total = 0.0;
  for (const auto& a : bal) {
    sum[a.model] += a.weight;
    if (a.model != 3) planar_total += a.weight;
  }
  EXPECT_NEAR(sum[0], 500.0 / 3.0, 1e-9);
  EXPECT_NEAR(sum[1], 500.0 / 3.0, 1e-9);
  EXPECT_NEAR(sum[2], 500.0 / 3.0, 1e-9);
  EXPECT_NEAR(planar_total, 500.0, 1e-9);
  EXPECT_EQ(sum[3], 40.0);  // the non-planar pairs keep their weight
  // alpha = 0.5: between (the large plane down, the small one up, by sqrt).
  c.exponent = 0.5;
  auto half = assoc;
  balance_planes(half, model, c);
  EXPECT_NEAR(half[0].weight, std::sqrt((500.0 / 3.0) / 300.0), 1e-12);
  EXPECT_NEAR(half[300].weight, std::sqrt((500.0 / 3.0) / 50.0), 1e-12);
}

}  // namespace
}  // namespace georeg::surfel
