#include "georeg/model/polygon_area.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace georeg::model {
namespace {

// Newell's method relative to a reference point o: with world coordinates of
// 10^6 m the products would lose the millimetres otherwise.
Eigen::Vector3d newell_about(const std::vector<Eigen::Vector3d>& ring, const Eigen::Vector3d& o) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  const std::size_t m = ring.size();
  if (m < 3) return n;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d a = ring[i] - o;
    const Eigen::Vector3d b = ring[(i + 1) % m] - o;
    n.x() += (a.y() - b.y()) * (a.z() + b.z());
    n.y() += (a.z() - b.z()) * (a.x() + b.x());
    n.z() += (a.x() - b.x()) * (a.y() + b.y());
  }
  return n;
}

const Eigen::Vector3d& reference_point(const Polygon& p) {
  static const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();
  return p.rings.empty() || p.rings[0].empty() ? kZero : p.rings[0][0];
}

}  // namespace

Eigen::Vector3d newell_normal(const std::vector<Eigen::Vector3d>& ring) {
  return ring.empty() ? Eigen::Vector3d::Zero() : newell_about(ring, ring[0]);
}

double ring_area(const std::vector<Eigen::Vector3d>& ring) { return 0.5 * newell_normal(ring).norm(); }

double polygon_area(const Polygon& polygon) {
  if (polygon.rings.empty()) return 0.0;
  const Eigen::Vector3d& o = reference_point(polygon);
  const Eigen::Vector3d n_ext = newell_about(polygon.rings[0], o);
  const double a_ext = 0.5 * n_ext.norm();
  if (a_ext <= 0.0) return 0.0;
  const Eigen::Vector3d u = n_ext / (2.0 * a_ext);
  double a = a_ext;
  // Holes are subtracted with their area projected onto the exterior's plane,
  // whatever their orientation in the file.
  for (std::size_t r = 1; r < polygon.rings.size(); ++r) a -= 0.5 * std::abs(newell_about(polygon.rings[r], o).dot(u));
  return std::max(a, 0.0);
}

bool polygon_plane(const Polygon& polygon, Eigen::Vector3d* n, Eigen::Vector3d* c) {
  if (polygon.rings.empty() || polygon.rings[0].size() < 3) return false;
  const auto& ring = polygon.rings[0];
  const Eigen::Vector3d& o = ring[0];
  const Eigen::Vector3d nn = newell_about(ring, o);
  const double len = nn.norm();
  // Relative threshold: a ring of extent L has |n| ~ L^2; below 1e-12 L^2 it is a line.
  double extent2 = 0.0;
  for (const auto& v : ring) extent2 = std::max(extent2, (v - o).squaredNorm());
  if (!(len > 1e-12 * extent2) || !std::isfinite(len)) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : ring) mean += v - o;
  mean /= static_cast<double>(ring.size());
  if (n) *n = nn / len;
  if (c) *c = o + mean;
  return true;
}

double polygon_planarity_error(const Polygon& polygon) {
  Eigen::Vector3d n, c;
  if (!polygon_plane(polygon, &n, &c)) return 0.0;
  double err = 0.0;
  for (const auto& ring : polygon.rings)
    for (const auto& v : ring) err = std::max(err, std::abs(n.dot(v - c)));
  return err;
}

}  // namespace georeg::model
