// Surfel statistics, neighbour lookup, serialisation and bad input of SurfelMap.
#include "georeg/surfel/surfel_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <algorithm>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <Eigen/Eigenvalues>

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


SurfelMapConfig one_level(double cell, int min_points = 10) {
  SurfelMapConfig c;
  c.cell_sizes_m = {cell};
  c.min_points = min_points;
  return c;
}

TEST(SurfelMap, PlaneAcrossManyCellsHasConsistentNormalsAndCounts) {
  std::mt19937 rng(2);
  SurfelMap m;  // default levels 4/2/1/0.5 m
  // Plane z = 0.3 x (slope), 16 m × 16 m, noise 5 mm.
  const Eigen::Vector3d u = Eigen::Vector3d(1, 0, 0.3), v(0, 1, 0);
  const auto pts = sample_plane({3.3, -2.1, 5.0}, u, v, 8.0, 0.005, 100000, rng);
  m.add(pts, Eigen::Isometry3d::Identity());
  m.finalize();
  ASSERT_EQ(m.num_levels(), 4u);
  const Eigen::Vector3d nrm = u.cross(v).normalized();
  for (std::size_t l = 0; l < m.num_levels(); ++l) {
    std::uint64_t total = 0;
    ASSERT_FALSE(m.surfels(l).empty());
    for (const Surfel& s : m.surfels(l)) {
      total += s.count;
      if (s.count < 100) continue;  // cells clipped to a corner are not plane-like
      EXPECT_GT(std::abs(s.normal.dot(nrm)), 0.99) << "level " << l;
      // The mean lies on the plane (within the noise).
      EXPECT_LT(std::abs((s.mean - Eigen::Vector3d(3.3, -2.1, 5.0)).dot(nrm)), 0.005);
    }
    EXPECT_LE(total, pts.size());
    EXPECT_GT(total, pts.size() * 9 / 10) << "most points sit in valid cells";
  }
  EXPECT_EQ(m.num_points(), pts.size());
  EXPECT_EQ(m.num_skipped(), 0u);
  EXPECT_DOUBLE_EQ(m.cell_size(0), 4.0);
  EXPECT_DOUBLE_EQ(m.cell_size(3), 0.5);
}

TEST(SurfelMap, CellsBelowMinPointsGiveNoSurfel) {
  SurfelMap m(one_level(1.0, 5));
  for (int i = 0; i < 4; ++i) m.add(Eigen::Vector3d(0.1 + 0.2 * i, 0.5, 0.5 + 0.01 * i));
  for (int i = 0; i < 5; ++i) m.add(Eigen::Vector3d(2.1 + 0.2 * i, 0.5, 0.5 + 0.01 * i * i));
  m.finalize();
  EXPECT_EQ(m.num_cells(0), 2u);
  ASSERT_EQ(m.surfels(0).size(), 1u);
  EXPECT_EQ(m.surfels(0)[0].count, 5u);
  EXPECT_EQ(m.surfel_cell(0, 0), (CellIndex{2, 0, 0}));
  EXPECT_EQ(m.find(0, CellIndex{0, 0, 0}), -1);
  EXPECT_EQ(m.find(0, CellIndex{2, 0, 0}), 0);
  // One more point makes the first cell valid; the old index stays valid.
  m.add(Eigen::Vector3d(0.9, 0.5, 0.6));
  EXPECT_TRUE(m.dirty());
  m.finalize();
  EXPECT_FALSE(m.dirty());
  ASSERT_EQ(m.surfels(0).size(), 2u);
  EXPECT_EQ(m.find(0, CellIndex{2, 0, 0}), 0);
  EXPECT_EQ(m.find(0, CellIndex{0, 0, 0}), 1);
}

TEST(SurfelMap, MeanAndCovarianceMatchDirectComputation) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 0.2);
  SurfelMap m(one_level(2.0, 3));
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d c(1001.0, -999.0, 3.0);  // centre of cell (500, -500, 1)
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p = c + Eigen::Vector3d(N(rng), 0.5 * N(rng), 0.3 * N(rng));
    if ((p - c).cwiseAbs().maxCoeff() < 0.99) pts.push_back(p);
  }
  for (const auto& p : pts) m.add(p);
  m.finalize();
  ASSERT_EQ(m.surfels(0).size(), 1u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(pts.size() - 1);
  const Surfel& s = m.surfels(0)[0];
  EXPECT_LT((s.mean - mean).norm(), 1e-9);
  EXPECT_LT((s.cov - cov).norm(), 1e-9);
  // Eigen-decomposition: cov · normal = λ0 · normal, ascending eigenvalues.
  EXPECT_LT((s.cov * s.normal - s.eigenvalues(0) * s.normal).norm(), 1e-9);
  EXPECT_LE(s.eigenvalues(0), s.eigenvalues(1));
  EXPECT_LE(s.eigenvalues(1), s.eigenvalues(2));
  EXPECT_GT(std::abs(s.normal.z()), 0.99);
  EXPECT_NEAR(s.planarity, (s.eigenvalues(1) - s.eigenvalues(0)) / s.eigenvalues(2), 1e-12);
  // Not degenerate: the regularised covariance equals the covariance.
  EXPECT_LT((s.cov_reg - s.cov).norm(), 1e-12);
}

TEST(SurfelMap, DegenerateCovariancesAreRegularised) {
  SurfelMapConfig cfg = one_level(1.0, 10);
  SurfelMap m(cfg);
  // A perfect plane (rank 2) in cell (0,0,0) and a perfect line (rank 1) in cell (3,0,0).
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) m.add(Eigen::Vector3d(0.05 + 0.09 * i, 0.05 + 0.09 * j, 0.5));
  for (int i = 0; i < 20; ++i) m.add(Eigen::Vector3d(3.02 + 0.048 * i, 0.5, 0.5));
  m.finalize();
  ASSERT_EQ(m.surfels(0).size(), 2u);
  const double floor = std::pow(cfg.min_sigma_rel * 1.0, 2);
  const Surfel& plane = m.surfels(0)[static_cast<std::size_t>(m.find(0, CellIndex{0, 0, 0}))];
  const Surfel& line = m.surfels(0)[static_cast<std::size_t>(m.find(0, CellIndex{3, 0, 0}))];
  EXPECT_NEAR(plane.eigenvalues(0), 0.0, 1e-15);
  EXPECT_GT(std::abs(plane.normal.z()), 1.0 - 1e-9);
  EXPECT_GT(plane.planarity, 0.99);
  for (const Surfel* s : {&plane, &line}) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s->cov_reg);
    EXPECT_NEAR(es.eigenvalues()(0), std::max(floor, cfg.min_eigen_ratio * s->eigenvalues(2)), 1e-15);
    EXPECT_NEAR(es.eigenvalues()(2), s->eigenvalues(2), 1e-12);  // large ones untouched
    EXPECT_TRUE(s->cov_reg.inverse().allFinite());
  }
  EXPECT_LT(line.planarity, 0.01);  // a line is not planar: λ1 ≈ λ0 ≈ 0
}

TEST(SurfelMap, StreamingBatchAndIncrementalAgree) {
  std::mt19937 rng(4);
  const auto pts = sample_plane({0.3, 0.2, 1.0}, Eigen::Vector3d(1, 0.2, 0), Eigen::Vector3d(0, 1, 0.5),
                                5.0, 0.02, 20000, rng);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(512.25, -77.5, 12.0);
  SurfelMap batch, stream, incremental;
  batch.add(pts, T);
  batch.finalize();
  for (const auto& p : pts) stream.add(T * p);
  stream.finalize();
  const std::vector<Eigen::Vector3d> first(pts.begin(), pts.begin() + 7000), second(pts.begin() + 7000, pts.end());
  incremental.add(first, T);
  incremental.finalize();
  incremental.add(second, T);
  incremental.finalize();
  for (std::size_t l = 0; l < batch.num_levels(); ++l) {
    ASSERT_EQ(batch.surfels(l).size(), stream.surfels(l).size());
    ASSERT_EQ(batch.surfels(l).size(), incremental.surfels(l).size());
    for (std::size_t i = 0; i < batch.surfels(l).size(); ++i) {
      const Surfel& a = batch.surfels(l)[i];
      const Surfel& b = stream.surfels(l)[i];  // same insertion order → bitwise equal
      EXPECT_EQ(a.count, b.count);
      EXPECT_EQ(a.mean, b.mean);
      EXPECT_EQ(a.cov, b.cov);
      const CellIndex c = batch.surfel_cell(l, i);
      const std::int64_t j = incremental.find(l, c);
      ASSERT_GE(j, 0);
      const Surfel& d = incremental.surfels(l)[static_cast<std::size_t>(j)];
      EXPECT_EQ(a.count, d.count);
      EXPECT_EQ(a.mean, d.mean);
      EXPECT_EQ(a.cov, d.cov);
    }
  }
}

TEST(SurfelMap, NeighboursAreTheValidSurfelsOfTheAdjacentCells) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  SurfelMap m(one_level(1.0, 3));
  for (int i = 0; i < 3000; ++i) m.add(Eigen::Vector3d(U(rng), U(rng), 0.5 * U(rng)));
  m.finalize();
  std::vector<std::uint32_t> nb;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p(U(rng), U(rng), 0.5 * U(rng));
    m.neighbours(0, p, nb);
    const CellIndex c = m.cell_of(0, p);
    std::vector<std::uint32_t> expect;
    for (std::uint32_t i = 0; i < m.surfels(0).size(); ++i) {
      const CellIndex s = m.surfel_cell(0, i);
      if (std::abs(s.x - c.x) <= 1 && std::abs(s.y - c.y) <= 1 && std::abs(s.z - c.z) <= 1)
        expect.push_back(i);
    }
    std::sort(nb.begin(), nb.end());
    EXPECT_EQ(nb, expect);
    // The 2×2×2 block: cells whose centres are within one cell of p per axis.
    std::uint32_t idx[kMaxNeighbours];
    const std::size_t n8 = m.neighbours(0, p, Neighbourhood::kCells8, idx);
    std::vector<std::uint32_t> got8(idx, idx + n8), expect8;
    for (std::uint32_t i = 0; i < m.surfels(0).size(); ++i) {
      const CellIndex s = m.surfel_cell(0, i);
      const Eigen::Vector3d centre(s.x + 0.5, s.y + 0.5, s.z + 0.5);
      if (((centre - p).cwiseAbs().array() < 1.0).all()) expect8.push_back(i);
    }
    std::sort(got8.begin(), got8.end());
    EXPECT_EQ(got8, expect8);
    EXPECT_LE(n8, 8u);
  }
}

TEST(SurfelMap, NonFiniteAndOutOfRangePointsAreSkippedAndCounted) {
  SurfelMap m(one_level(0.5, 3));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  m.add(Eigen::Vector3d(nan, 0, 0));
  m.add(Eigen::Vector3d(0, inf, 0));
  m.add(Eigen::Vector3d(0, 0, 1e7));  // 2e7 cells: beyond the ±2^20-cell grid
  std::vector<Eigen::Vector3f> pts = {{0.1f, 0.1f, 0.1f}, {0.2f, 0.1f, 0.1f}, {0.1f, 0.2f, 0.15f},
                                      {std::nanf(""), 0.f, 0.f}};
  m.add(pts, Eigen::Isometry3d::Identity());
  m.finalize();
  EXPECT_EQ(m.num_skipped(), 4u);
  EXPECT_EQ(m.num_points(), 3u);
  ASSERT_EQ(m.surfels(0).size(), 1u);
  EXPECT_TRUE(m.surfels(0)[0].mean.allFinite());
  // Lookups far outside the grid are simply empty.
  EXPECT_EQ(m.find(0, CellIndex{std::numeric_limits<std::int32_t>::max(), 0, 0}), -1);
  std::vector<std::uint32_t> nb;
  EXPECT_EQ(m.neighbours(0, Eigen::Vector3d(1e12, 0, 0), nb), 0u);
}

TEST(SurfelMap, EmptyMapIsUsable) {
  SurfelMap m;
  m.finalize();
  for (std::size_t l = 0; l < m.num_levels(); ++l) EXPECT_TRUE(m.surfels(l).empty());
  std::vector<std::uint32_t> nb;
  EXPECT_EQ(m.neighbours(0, Eigen::Vector3d::Zero(), nb), 0u);
  std::stringstream ss;
  m.serialize(ss);
  const SurfelMap back = SurfelMap::deserialize(ss);
  EXPECT_EQ(back.num_levels(), m.num_levels());
  EXPECT_EQ(back.num_points(), 0u);
}

TEST(SurfelMap, InvalidConfigIsAnInputErrorNamingTheField) {
  auto expect_field = [](SurfelMapConfig c, const std::string& field) {
    try {
      SurfelMap m(c);
      FAIL() << "accepted bad " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), InputError::field(field));
      EXPECT_NE(std::string(e.what()).find("SurfelMapConfig"), std::string::npos);
    }
  };
  SurfelMapConfig c;
  c.cell_sizes_m = {};
  expect_field(c, "cell_sizes_m");
  c.cell_sizes_m = {1.0, -2.0};
  expect_field(c, "cell_sizes_m");
  c.cell_sizes_m = {std::numeric_limits<double>::quiet_NaN()};
  expect_field(c, "cell_sizes_m");
  c = {};
  c.min_points = 2;
  expect_field(c, "min_points");
  c = {};
  c.min_sigma_rel = 0.0;
  expect_field(c, "min_sigma_rel");
  c = {};
  c.min_eigen_ratio = 1.5;
  expect_field(c, "min_eigen_ratio");
}

SurfelMap random_map(unsigned seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-6.0, 6.0);
  SurfelMapConfig cfg;
  cfg.cell_sizes_m = {2.0, 1.0};
  cfg.min_points = 4;
  SurfelMap m(cfg);
  for (std::size_t i = 0; i < n; ++i) m.add(Eigen::Vector3d(U(rng), U(rng), 0.2 * U(rng)));
  return m;
}

void expect_identical(const SurfelMap& a, const SurfelMap& b) {
  ASSERT_EQ(a.num_levels(), b.num_levels());
  EXPECT_EQ(a.config().cell_sizes_m, b.config().cell_sizes_m);
  EXPECT_EQ(a.config().min_points, b.config().min_points);
  EXPECT_EQ(a.num_points(), b.num_points());
  EXPECT_EQ(a.num_skipped(), b.num_skipped());
  EXPECT_EQ(a.dirty(), b.dirty());
  for (std::size_t l = 0; l < a.num_levels(); ++l) {
    EXPECT_EQ(a.num_cells(l), b.num_cells(l));
    ASSERT_EQ(a.surfels(l).size(), b.surfels(l).size());
    for (std::size_t i = 0; i < a.surfels(l).size(); ++i) {
      const Surfel &x = a.surfels(l)[i], &y = b.surfels(l)[i];
      EXPECT_EQ(a.surfel_cell(l, i), b.surfel_cell(l, i));
      EXPECT_EQ(x.count, y.count);
      EXPECT_EQ(x.mean, y.mean);
      EXPECT_EQ(x.cov, y.cov);
      EXPECT_EQ(x.cov_reg, y.cov_reg);
      EXPECT_EQ(x.normal, y.normal);
      EXPECT_EQ(x.eigenvalues, y.eigenvalues);
      EXPECT_EQ(x.planarity, y.planarity);
    }
  }
}

TEST(SurfelMap, SerialisationRoundTripIsExact) {
  SurfelMap m = random_map(6, 5000);
  m.add(Eigen::Vector3d(std::nan(""), 0, 0));  // counted as skipped
  m.finalize();
  m.add(Eigen::Vector3d(0.1, 0.1, 0.1));  // leave one cell dirty
  std::stringstream ss;
  m.serialize(ss);
  SurfelMap back = SurfelMap::deserialize(ss, "test.surfels");
  expect_identical(m, back);
  // The accumulators survive: adding the same points to both gives the same maps.
  for (SurfelMap* x : {&m, &back}) {
    for (int i = 0; i < 50; ++i) x->add(Eigen::Vector3d(0.01 * i, -0.02 * i, 0.03));
    x->finalize();
  }
  expect_identical(m, back);
  // And the neighbour hash is rebuilt.
  std::vector<std::uint32_t> a, b;
  m.neighbours(1, Eigen::Vector3d(0.3, 0.4, 0.0), a);
  back.neighbours(1, Eigen::Vector3d(0.3, 0.4, 0.0), b);
  EXPECT_EQ(a, b);
  EXPECT_FALSE(a.empty());
}

TEST(SurfelMap, MapWrittenWithoutCellsLoadsReadOnlyWithTheSameSurfelsAndQueries) {
  SurfelMap m = random_map(8, 5000);
  m.finalize();
  std::stringstream full, lean;
  m.serialize(full);
  m.serialize(lean, SurfelMap::CellData::kDrop);
  EXPECT_LT(lean.str().size(), full.str().size());  // the accumulators are gone
  const SurfelMap back = SurfelMap::deserialize(lean, "lean.surfels");
  EXPECT_TRUE(back.read_only());
  EXPECT_FALSE(SurfelMap::deserialize(full, "full.surfels").read_only());
  EXPECT_EQ(back.num_points(), m.num_points());
  for (std::size_t l = 0; l < m.num_levels(); ++l) {
    ASSERT_EQ(back.surfels(l).size(), m.surfels(l).size());
    EXPECT_EQ(back.num_cells(l), m.surfels(l).size());  // cells with a surfel
    for (std::size_t i = 0; i < m.surfels(l).size(); ++i) {
      EXPECT_EQ(back.surfel_cell(l, i), m.surfel_cell(l, i));
      EXPECT_EQ(back.surfels(l)[i].mean, m.surfels(l)[i].mean);
      EXPECT_EQ(back.surfels(l)[i].cov_reg, m.surfels(l)[i].cov_reg);
      EXPECT_EQ(back.find(l, m.surfel_cell(l, i)), static_cast<std::int64_t>(i));
    }
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, 0.4, 0.0), Eigen::Vector3d(-4.2, 3.1, 0.5)}) {
      std::vector<std::uint32_t> a, b;
      m.neighbours(l, p, a);
      back.neighbours(l, p, b);
      EXPECT_EQ(a, b);
    }
  }
  // Written again (either way), it is the same lean map.
  std::stringstream again;
  back.serialize(again);
  EXPECT_EQ(again.str(), lean.str());
  SurfelMap w = back;
  EXPECT_THROW(w.add(Eigen::Vector3d(0.1, 0.2, 0.3)), std::logic_error);
  EXPECT_THROW(w.add(std::vector<Eigen::Vector3d>{{0.1, 0.2, 0.3}}, Eigen::Isometry3d::Identity()), std::logic_error);
  w.clear();  // a cleared map is an empty writable one
  EXPECT_FALSE(w.read_only());
  w.add(Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(w.num_points(), 1u);
}

TEST(SurfelMap, LeanStreamsWithDuplicateOrCorruptSurfelsAreInputErrors) {
  SurfelMapConfig cfg;
  cfg.cell_sizes_m = {1.0};
  cfg.min_points = 3;
  SurfelMap m(cfg);
  for (int i = 0; i < 20; ++i) m.add(Eigen::Vector3d(0.1 + 0.04 * i, 0.2 + 0.03 * (i % 5), 0.5 + 0.01 * (i % 3)));
  for (int i = 0; i < 20; ++i) m.add(Eigen::Vector3d(3.1 + 0.04 * i, 0.2 + 0.03 * (i % 5), 0.5 + 0.01 * (i % 3)));
  m.finalize();
  ASSERT_EQ(m.surfels(0).size(), 2u);
  std::stringstream ss;
  m.serialize(ss, SurfelMap::CellData::kDrop);
  const std::string bytes = ss.str();
  // Layout: 8 magic, 4 version, 4 levels, 8 cell size, 4 min_points, 8 + 8 floors, 8 + 8 counts,
  // then 1 flag, 8 surfel count, per surfel 8 key + fields.
  const std::size_t first = 8 + 4 + 4 + 8 + 4 + 16 + 16 + 1 + 8;
  const std::size_t record = 8 + 28 * 8 + 4;
  ASSERT_EQ(bytes.size(), first + 2 * record);
  auto refused_at = [](const std::string& b) -> std::string {
    std::istringstream in(b);
    try {
      SurfelMap::deserialize(in, "lean.surfels");
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "lean.surfels");
      return e.where() + ": " + e.message();
    }
    return "accepted";
  };
  std::string dup = bytes;
  std::memcpy(dup.data() + first + record, dup.data() + first, 8);  // second surfel claims the first one's cell
  EXPECT_NE(refused_at(dup).find("two surfels for one cell"), std::string::npos) << refused_at(dup);
  std::string nan = bytes;
  const double q = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(nan.data() + first + record + 8 + 3 * 8, &q, 8);  // the second surfel's covariance
  EXPECT_EQ(refused_at(nan), "byte " + std::to_string(first + record + 8 + 3 * 8) +
                                 ": expected a finite surfel covariance");
  std::string flag = bytes;
  flag[first - 9] = 7;
  EXPECT_NE(refused_at(flag).find("cell data flag"), std::string::npos);
}

TEST(SurfelMap, TruncatedOrCorruptStreamsAreInputErrors) {
  SurfelMap m = random_map(7, 300);
  m.finalize();
  std::stringstream ss;
  m.serialize(ss);
  const std::string bytes = ss.str();
  // Every truncation is refused with the byte offset, never a crash.
  const std::size_t step = bytes.size() / 150 + 1;
  for (std::size_t len = 0; len < bytes.size(); len += step) {
    std::istringstream in(bytes.substr(0, len));
    try {
      SurfelMap::deserialize(in, "cut.surfels");
      FAIL() << "accepted a stream cut at " << len;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "cut.surfels");
      EXPECT_EQ(e.where().rfind("byte ", 0), 0u) << e.what();
    }
  }
  auto expect_refused = [&](std::string b, const std::string& what) {
    std::istringstream in(b);
    try {
      SurfelMap::deserialize(in, "bad.surfels");
      FAIL() << "accepted " << what;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "bad.surfels");
    }
  };
  std::string bad = bytes;
  bad[0] = 'X';
  expect_refused(bad, "a wrong magic");
  bad = bytes;
  bad[8] = 9;  // version
  expect_refused(bad, "a wrong version");
  bad = bytes;
  const double neg = -1.0;
  std::memcpy(&bad[16], &neg, sizeof(neg));  // first cell size
  expect_refused(bad, "a negative cell size");
  // Header: magic 8, version 4, levels 4, 2 cell sizes 16, min_points 4,
  // 2 doubles 16, 2 counts 16 = 68; then level 0: cell data flag (1), cell
  // count (8), cells (key 8, n 4, dirty 1, Σd 24, Σddᵀ 48).
  bad = bytes;
  const double nan = std::nan("");
  std::memcpy(&bad[77 + 8 + 4 + 1], &nan, sizeof(nan));
  expect_refused(bad, "a NaN accumulator");
  bad = bytes;
  const std::uint64_t huge = ~std::uint64_t{0};
  std::memcpy(&bad[69], &huge, sizeof(huge));  // cell count of level 0
  expect_refused(bad, "a huge cell count");
}
}  // namespace
}  // namespace georeg::surfel
