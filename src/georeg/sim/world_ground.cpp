// The true ground: the model DEM plus what a DEM smooths away (DESIGN.md §7
// "the DEM is smoother than the ground"): smooth deviations, small-scale
// roughness and kerbs between carriageway and sidewalks.
#include <algorithm>
#include <cmath>

#include "georeg/sim/sim_random.h"
#include "georeg/sim/world_detail.h"

namespace georeg::sim::detail {
namespace {

/// Value noise: N(0,1) values on a lattice of spacing `scale`, smoothstep-interpolated.
class ValueNoise {
 public:
  ValueNoise(std::uint64_t seed, double scale) : seed_(seed), scale_(scale) {}
  double operator()(double x, double y) const {
    const double gx = x / scale_, gy = y / scale_;
    const double fx0 = std::floor(gx), fy0 = std::floor(gy);
    const long long ix = static_cast<long long>(fx0), iy = static_cast<long long>(fy0);
    auto s = [](double t) { return t * t * (3.0 - 2.0 * t); };
    const double fx = s(gx - fx0), fy = s(gy - fy0);
    const double v00 = lattice(ix, iy), v10 = lattice(ix + 1, iy), v01 = lattice(ix, iy + 1),
                 v11 = lattice(ix + 1, iy + 1);
    return (1 - fy) * ((1 - fx) * v00 + fx * v10) + fy * ((1 - fx) * v01 + fx * v11);
  }

 private:
  double lattice(long long ix, long long iy) const {
    SplitMix r(substream(seed_, static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(iy)));
    return r.normal();
  }
  std::uint64_t seed_;
  double scale_;
};

/// Rescales field f (over the grid) to zero mean and standard deviation sigma.
void normalise(std::vector<float>& f, double sigma) {
  if (f.empty()) return;
  double m = 0, q = 0;
  for (float v : f) m += v;
  m /= static_cast<double>(f.size());
  for (float v : f) q += (v - m) * (v - m);
  const double sd = std::sqrt(q / static_cast<double>(f.size()));
  const double k = sd > 0 ? sigma / sd : 0.0;
  for (float& v : f) v = static_cast<float>((v - m) * k);
}

}  // namespace

TerrainGrid make_ground(const model::Dem& dem, const Eigen::Vector3d& origin, const Eigen::AlignedBox2d& b,
                        const Occupancy& occ, const WorldConfig& cfg, std::uint64_t seed) {
  TerrainGrid G;
  G.cell = cfg.ground_cell_m;
  G.x0 = std::floor(b.min().x() / G.cell) * G.cell;
  G.y0 = std::floor(b.min().y() / G.cell) * G.cell;
  G.nx = static_cast<int>(std::ceil((b.max().x() - G.x0) / G.cell)) + 1;
  G.ny = static_cast<int>(std::ceil((b.max().y() - G.y0) / G.cell)) + 1;
  const std::size_t n = static_cast<std::size_t>(G.nx) * static_cast<std::size_t>(G.ny);
  G.z.assign(n, 0.0f);

  // DEM height (clamped into the DEM; NoData → the DEM's mean).
  double mean = 0.0;
  std::size_t valid = 0;
  for (float v : dem.z)
    if (std::isfinite(v)) {
      mean += v;
      ++valid;
    }
  mean = valid ? mean / static_cast<double>(valid) : origin.z();
  auto dem_h = [&](double xw, double yw) {
    if (dem.empty()) return mean;
    const double x = std::clamp(xw, dem.x_min + 0.5 * dem.cell_x, dem.x_max() - 0.5 * dem.cell_x);
    const double y = std::clamp(yw, dem.y_min() + 0.5 * dem.cell_y, dem.y_max - 0.5 * dem.cell_y);
    const double h = dem.height_at(x, y);
    return std::isfinite(h) ? h : mean;
  };

  std::vector<float> rough(n), smooth(n);
  const ValueNoise nr(substream(seed, 1), cfg.ground_roughness_scale_m);
  const ValueNoise ns(substream(seed, 2), cfg.dem_error_scale_m);
  bool has_streets = false;
  for (std::uint8_t v : occ.c) has_streets |= v == kCarriageway;
  for (int iy = 0; iy < G.ny; ++iy)
    for (int ix = 0; ix < G.nx; ++ix) {
      const double x = G.x0 + ix * G.cell, y = G.y0 + iy * G.cell;
      const std::size_t k = static_cast<std::size_t>(iy) * static_cast<std::size_t>(G.nx) + static_cast<std::size_t>(ix);
      rough[k] = static_cast<float>(nr(x, y) + 0.5 * nr(2.1 * x + 17.0, 2.1 * y - 5.0));
      smooth[k] = static_cast<float>(ns(x, y));
      G.z[k] = static_cast<float>(dem_h(x + origin.x(), y + origin.y()) - origin.z());
    }
  normalise(rough, cfg.ground_roughness_m);
  normalise(smooth, cfg.dem_error_m);
  for (int iy = 0; iy < G.ny; ++iy)
    for (int ix = 0; ix < G.nx; ++ix) {
      const double x = G.x0 + ix * G.cell, y = G.y0 + iy * G.cell;
      const std::size_t k = static_cast<std::size_t>(iy) * static_cast<std::size_t>(G.nx) + static_cast<std::size_t>(ix);
      // Kerbs: the carriageway lies kerb_height below sidewalks and blocks
      // (split symmetrically about the DEM, which averages both).
      double kerb = 0.0;
      if (has_streets) kerb = (occ.at(x, y) == kCarriageway ? -0.5 : 0.5) * cfg.kerb_height_m;
      G.z[k] += rough[k] + smooth[k] + static_cast<float>(kerb);
    }
  return G;
}

}  // namespace georeg::sim::detail
