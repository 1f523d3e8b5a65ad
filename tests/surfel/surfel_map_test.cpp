// Surfel statistics, neighbour lookup, serialisation and bad input of SurfelMap.
#include "georeg/surfel/surfel_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::surfel {
namespace {

// Points uniformly on the plane through `origin` spanned by u, v (extent ±half),
// with Gaussian noise sigma along the normal.
std::vector<Eigen::Vector3d> sample_plane(const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                                          const Eigen::Vector3d& v, double half, double sigma,
                                          int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-half, half);
  std::normal_distribution<double> N(0.0, sigma);
  const Eigen::Vector3d nrm = u.cross(v).normalized();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) pts.push_back(origin + U(rng) * u + U(rng) * v + N(rng) * nrm);
  return pts;
}

TEST(SurfelMap, PlaneStatisticsMatchTheSampledPlane) {
  std::mt19937 rng(1);
  SurfelMapConfig cfg;
  cfg.cell_sizes_m = {2.0};
  SurfelMap m(cfg);
  // A tilted plane patch fully inside one 2 m cell, far from the origin
  // (cell index ~ 1e5) to exercise the cell-centred accumulation.
  const Eigen::Vector3d c(200001.0, -300001.0, 41.0);
  const Eigen::Vector3d u = Eigen::Vector3d(1, 0, 0.3).normalized();
  const Eigen::Vector3d v = Eigen::Vector3d(0, 1, -0.2).normalized();
  const double sigma = 0.01, half = 0.5;
  const int n = 20000;
  for (const auto& p : sample_plane(c, u, v, half, sigma, n, rng)) m.add(p);
  m.finalize();
  ASSERT_EQ(m.surfels(0).size(), 1u);
  const Surfel& s = m.surfels(0)[0];
  EXPECT_EQ(s.count, static_cast<std::uint32_t>(n));
  // Mean: uniform on [-h,h]² has std h/sqrt(3) per axis → error of the mean ~ 0.3/sqrt(n).
  EXPECT_LT((s.mean - c).norm(), 0.01);
  const Eigen::Vector3d nrm = u.cross(v).normalized();
  EXPECT_GT(std::abs(s.normal.dot(nrm)), 0.9999);
  EXPECT_NEAR(s.eigenvalues(0), sigma * sigma, 0.1 * sigma * sigma);
  // In-plane variance of U(-h,h) is h²/3 (u, v are not orthogonal: check the sum).
  const double in_plane = (s.eigenvalues(1) + s.eigenvalues(2));
  EXPECT_GT(in_plane, 0.5 * half * half / 3.0);
  EXPECT_GT(s.planarity, 0.5);
  EXPECT_LE(s.planarity, 1.0);
  EXPECT_TRUE(s.cov.isApprox(s.cov.transpose()));
}

}  // namespace
}  // namespace georeg::surfel
