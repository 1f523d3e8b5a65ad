// Primitive meshes for the clutter of the true world.
#include <cmath>
#include <numbers>

#include "georeg/sim/world_detail.h"

namespace georeg::sim::detail {
namespace {
Eigen::Vector3f shape_f(const Eigen::Vector3d& v) { return v.cast<float>(); }
}  // namespace

void add_box(Mesh& m, const Eigen::Isometry3d& T, const Eigen::Vector3d& h, sensors::Label l) {
  Eigen::Vector3d c[8];
  for (int i = 0; i < 8; ++i)
    c[i] = T * Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  // Faces as quads (outward winding).
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& k : q) m.add_quad(shape_f(c[k[0]]), shape_f(c[k[1]]), shape_f(c[k[2]]), shape_f(c[k[3]]), l);
}

void add_prism(Mesh& m, const Eigen::Vector3d& base, double r, double h, int sides, sensors::Label l) {
  const Eigen::Vector3d top = base + Eigen::Vector3d(0, 0, h);
  for (int i = 0; i < sides; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / sides, a1 = 2.0 * std::numbers::pi * (i + 1) / sides;
    const Eigen::Vector3d d0(r * std::cos(a0), r * std::sin(a0), 0.0), d1(r * std::cos(a1), r * std::sin(a1), 0.0);
    m.add_quad(shape_f(base + d0), shape_f(base + d1), shape_f(top + d1), shape_f(top + d0), l);
    m.add_triangle(shape_f(top), shape_f(top + d0), shape_f(top + d1), l);
  }
}

void add_blob(Mesh& m, const Eigen::Vector3d& c, const Eigen::Vector3d& radii, const Eigen::Matrix3d& R,
              sensors::Label l) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const Eigen::Vector3d v[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  const int base = static_cast<int>(m.vertices.size());
  for (const auto& p : v) m.vertices.push_back(shape_f(c + R * (p.normalized().cwiseProduct(radii))));
  for (const auto& fc : faces) {
    m.triangles.emplace_back(base + fc[0], base + fc[1], base + fc[2]);
    m.labels.push_back(l);
  }
}

void append_transformed(Mesh& dst, const Mesh& src, const Eigen::Isometry3d& T) {
  const int base = static_cast<int>(dst.vertices.size());
  for (const auto& p : src.vertices) dst.vertices.push_back((T * p.cast<double>()).cast<float>());
  for (const auto& t : src.triangles) dst.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  dst.labels.insert(dst.labels.end(), src.labels.begin(), src.labels.end());
}

Mesh person_mesh(double height) {
  // Legs + torso as a box column, head as a blob; proportions of an adult.
  Mesh m;
  const auto P = sensors::Label::kPerson;
  const double leg = 0.47 * height, torso = 0.35 * height, head = 0.13 * height;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0.1, 0.5 * leg);
  add_box(m, T, Eigen::Vector3d(0.09, 0.08, 0.5 * leg), P);
  T.translation() = Eigen::Vector3d(0, -0.1, 0.5 * leg);
  add_box(m, T, Eigen::Vector3d(0.09, 0.08, 0.5 * leg), P);
  T.translation() = Eigen::Vector3d(0, 0, leg + 0.5 * torso);
  add_box(m, T, Eigen::Vector3d(0.13, 0.22, 0.5 * torso), P);
  add_blob(m, Eigen::Vector3d(0, 0, leg + torso + 0.5 * head), Eigen::Vector3d(0.1, 0.09, 0.5 * head),
           Eigen::Matrix3d::Identity(), P);
  return m;
}

Mesh car_mesh(double length, double width, double height) {
  Mesh m;
  const auto V = sensors::Label::kVehicle;
  const double clearance = 0.18, body = 0.5 * height, cabin = height - clearance - body;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, clearance + 0.5 * body);
  add_box(m, T, Eigen::Vector3d(0.5 * length, 0.5 * width, 0.5 * body), V);
  T.translation() = Eigen::Vector3d(-0.05 * length, 0, clearance + body + 0.5 * cabin);
  add_box(m, T, Eigen::Vector3d(0.28 * length, 0.45 * width, 0.5 * cabin), V);
  // Wheels (the gap under the body lets low rays through, as under a real car).
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      T.translation() = Eigen::Vector3d(sx * 0.33 * length, sy * 0.42 * width, 0.5 * (clearance + 0.15));
      add_box(m, T, Eigen::Vector3d(0.3, 0.1, 0.5 * (clearance + 0.15)), V);
    }
  return m;
}

}  // namespace georeg::sim::detail
