// Mesh, TerrainGrid and MovingObject basics of world.h.
#include <algorithm>
#include <cmath>

#include "georeg/sim/world.h"

namespace georeg::sim {

void Mesh::append(const Mesh& other) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

void Mesh::add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                        sensors::Label l) {
  const int base = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  triangles.emplace_back(base, base + 1, base + 2);
  labels.push_back(l);
}

void Mesh::add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                    const Eigen::Vector3f& d, sensors::Label l) {
  const int base = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  vertices.push_back(d);
  triangles.emplace_back(base, base + 1, base + 2);
  triangles.emplace_back(base, base + 2, base + 3);
  labels.push_back(l);
  labels.push_back(l);
}

double Mesh::area() const {
  double a = 0.0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d p0 = vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d p1 = vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d p2 = vertices[static_cast<std::size_t>(t[2])].cast<double>();
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

double TerrainGrid::height(double x, double y) const {
  if (nx < 2 || ny < 2) return z.empty() ? 0.0 : z.front();
  const double gx = std::clamp((x - x0) / cell, 0.0, static_cast<double>(nx - 1));
  const double gy = std::clamp((y - y0) / cell, 0.0, static_cast<double>(ny - 1));
  const int ix = std::min(static_cast<int>(gx), nx - 2);
  const int iy = std::min(static_cast<int>(gy), ny - 2);
  const double fx = gx - ix, fy = gy - iy;
  const double z00 = at(ix, iy), z10 = at(ix + 1, iy), z11 = at(ix + 1, iy + 1), z01 = at(ix, iy + 1);
  // Triangles (v00, v10, v11) and (v00, v11, v01): split along the v00-v11 diagonal.
  if (fx >= fy) return z00 + fx * (z10 - z00) + fy * (z11 - z10);
  return z00 + fy * (z01 - z00) + fx * (z11 - z01);
}

Eigen::Isometry3d World::mover_pose(std::size_t i, double t) const {
  const MovingObject& m = movers.at(i);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (m.path.empty()) return T;
  if (m.path.size() == 1) {
    T.translation() = m.path.front();
    return T;
  }
  std::vector<double> s(m.path.size(), 0.0);
  for (std::size_t k = 1; k < m.path.size(); ++k) s[k] = s[k - 1] + (m.path[k] - m.path[k - 1]).head<2>().norm();
  const double L = s.back();
  if (L <= 0.0) {
    T.translation() = m.path.front();
    return T;
  }
  // Back and forth along the path: arc length u in [0, 2L).
  double u = std::fmod(m.phase_m + m.speed_mps * t, 2.0 * L);
  if (u < 0.0) u += 2.0 * L;
  const bool back = u > L;
  const double arc = back ? 2.0 * L - u : u;
  std::size_t k = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), arc) - s.begin());
  k = std::clamp<std::size_t>(k, 1, m.path.size() - 1);
  const double seg = s[k] - s[k - 1];
  const double f = seg > 0.0 ? (arc - s[k - 1]) / seg : 0.0;
  const Eigen::Vector3d p = m.path[k - 1] + f * (m.path[k] - m.path[k - 1]);
  Eigen::Vector2d d = (m.path[k] - m.path[k - 1]).head<2>();
  if (back) d = -d;
  const double yaw = std::atan2(d.y(), d.x());
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

}  // namespace georeg::sim
