#pragma once
// A synthetic scene for the georef tests: flat ground at z = 0 over
// [-40, 40]^2 plus boxes and/or a corridor of two long parallel walls, its
// dense surface samples (the "model cloud"), its height map and LiDAR scans
// ray-marched through it.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "georeg/model/height_map.h"

namespace georeg::test {

using Eigen::Vector3d;

struct Box {
  double x0, x1, y0, y1, h;
};

struct Scene {
  std::vector<Box> boxes;
  bool corridor = false;  // walls at y = +-6, all along x
  bool ground = true;
  double half_extent = 40.0;  // the ground covers [-half_extent, half_extent]^2

  double height(double x, double y) const {
    double h = ground ? 0.0 : std::nan("");
    for (const auto& b : boxes) {
      if (x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1) h = std::max(ground ? h : 0.0, b.h);
    }
    if (corridor && (std::abs(y - 6.0) < 0.15 || std::abs(y + 6.0) < 0.15)) h = 8.0;
    return h;
  }

  // Dense samples of the scene surfaces (the "model cloud").
  std::vector<Vector3d> samples(double step) const {
    std::vector<Vector3d> out;
    for (double x = -half_extent; x < half_extent; x += step) {
      for (double y = -half_extent; y < half_extent; y += step) {
        const double h = height(x, y);
        if (!std::isnan(h)) out.emplace_back(x, y, h);
      }
    }
    auto wall = [&](Vector3d a, Vector3d b, double h) {
      const double len = (b - a).norm();
      for (double s = 0; s < len; s += step) {
        for (double z = 0; z < h; z += step) {
          Vector3d p = a + (b - a) * (s / len);
          p.z() = z;
          out.push_back(p);
        }
      }
    };
    for (const auto& b : boxes) {
      wall({b.x0, b.y0, 0}, {b.x1, b.y0, 0}, b.h);
      wall({b.x1, b.y0, 0}, {b.x1, b.y1, 0}, b.h);
      wall({b.x1, b.y1, 0}, {b.x0, b.y1, 0}, b.h);
      wall({b.x0, b.y1, 0}, {b.x0, b.y0, 0}, b.h);
    }
    if (corridor) {
      wall({-40, 6, 0}, {40, 6, 0}, 8.0);
      wall({-40, -6, 0}, {40, -6, 0}, 8.0);
    }
    return out;
  }
};

inline model::HeightMap rasterize(const Scene& s) {
  const int n = static_cast<int>(std::lround(2.0 * s.half_extent / 0.25));
  model::HeightMap m(-s.half_extent, -s.half_extent, 0.25, n, n);
  for (int iy = 0; iy < m.ny(); ++iy) {
    for (int ix = 0; ix < m.nx(); ++ix) {
      m.data()[static_cast<std::size_t>(iy) * m.nx() + ix] = float(s.height(m.center_x(ix), m.center_y(iy)));
    }
  }
  return m;
}

// A LiDAR scan by ray marching the scene's height field from `o` (map frame).
inline std::vector<Vector3d> cast_scan(const Scene& s, const Vector3d& o, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Vector3d> pts;
  for (int a = 0; a < 360; a += 2) {
    for (int e = -60; e <= 10; e += 3) {
      const double az = a * M_PI / 180.0, el = e * M_PI / 180.0;
      const Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      for (double r = 0.5; r < 35.0; r += 0.02) {
        const Vector3d p = o + r * d;
        if (std::abs(p.x()) >= s.half_extent || std::abs(p.y()) >= s.half_extent) break;
        const double h = s.height(p.x(), p.y());
        if (!std::isnan(h) && p.z() <= h) {
          pts.push_back(o + (r - 0.01 + noise(rng)) * d);  // mid of the last 2 cm step
          break;
        }
      }
    }
  }
  return pts;
}

// A spinning-LiDAR scan with exact ray casting (ground plane and boxes, no
// corridor): `rings` beams evenly over [el_min_deg, el_max_deg], `columns`
// azimuths, returns up to max_range_m with 2 cm range noise (map frame).
inline std::vector<Vector3d> cast_scan_exact(const Scene& s, const Vector3d& o, int rings, int columns,
                                             double el_min_deg, double el_max_deg, double max_range_m,
                                             std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Vector3d> pts;
  for (int c = 0; c < columns; ++c) {
    const double az = 2.0 * M_PI * c / columns;
    for (int r = 0; r < rings; ++r) {
      const double el = (el_min_deg + (el_max_deg - el_min_deg) * r / std::max(rings - 1, 1)) * M_PI / 180.0;
      const Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double t_best = max_range_m;
      if (s.ground && d.z() < 0.0) t_best = std::min(t_best, -o.z() / d.z());
      for (const auto& b : s.boxes) {  // slab test against [x0,x1] x [y0,y1] x [0,h]
        double t0 = 0.0, t1 = t_best;
        const double lo[3] = {b.x0, b.y0, 0.0}, hi[3] = {b.x1, b.y1, b.h};
        bool miss = false;
        for (int k = 0; k < 3 && !miss; ++k) {
          if (std::abs(d[k]) < 1e-12) {
            miss = o[k] < lo[k] || o[k] > hi[k];
            continue;
          }
          double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
          miss = t0 > t1;
        }
        if (!miss && t0 > 0.0) t_best = std::min(t_best, t0);
      }
      if (t_best >= max_range_m) continue;
      const Vector3d p = o + (t_best + noise(rng)) * d;
      if (std::abs(p.x()) >= s.half_extent || std::abs(p.y()) >= s.half_extent) continue;
      pts.push_back(p);
    }
  }
  return pts;
}

}  // namespace georeg::test
