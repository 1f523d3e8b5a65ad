#include "georeg/surfel/plane_balance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>

namespace georeg::surfel {
namespace {
constexpr double kSteepNz = 0.7;  // |n_z| below this: a wall-like plane (sign fixed by azimuth)

long long bin_of(double x, double step) { return static_cast<long long>(std::floor(x / step + 0.5)); }
}  // namespace

long long plane_bin(const Surfel& m, const PlaneBalanceConfig& c) {
  if (!(m.eigenvalues(0) <= c.planar_ratio * m.eigenvalues(1))) return -1;
  Eigen::Vector3d n = m.normal;
  const double bin_rad = c.normal_bin_deg * std::numbers::pi / 180.0;
  std::uint64_t kind = 0, b1 = 0, b2 = 0;
  if (std::abs(n.z()) < kSteepNz) {
    // Wall-like: azimuth bins over the full circle, centred on the axes; a
    // normal in the second half of the circle is flipped onto its opposite
    // bin, so both signs of one plane's normal (even at azimuth ≈ 0°/180°,
    // where noise flips the sign of n_y) land in the same bin.
    const int n_full = 2 * std::max(1, static_cast<int>(std::lround(180.0 / c.normal_bin_deg)));
    const double step = 2.0 * std::numbers::pi / n_full;
    double az = std::atan2(n.y(), n.x());
    if (az < 0.0) az += 2.0 * std::numbers::pi;
    int b = static_cast<int>(std::floor(az / step + 0.5)) % n_full;
    if (b >= n_full / 2) {
      n = -n;
      b -= n_full / 2;
    }
    kind = 1;
    b1 = static_cast<std::uint64_t>(b) & 0xff;
    b2 = static_cast<std::uint64_t>(bin_of(std::asin(std::clamp(n.z(), -1.0, 1.0)), bin_rad) + 128) & 0xff;
  } else {
    // Roof- or ground-like: n_z > 0, Cartesian bins of (n_x, n_y) centred on 0.
    if (n.z() < 0.0) n = -n;
    const double step = 2.0 * std::sin(0.5 * bin_rad);
    b1 = static_cast<std::uint64_t>(bin_of(n.x(), step) + 128) & 0xff;
    b2 = static_cast<std::uint64_t>(bin_of(n.y(), step) + 128) & 0xff;
  }
  const auto bd = static_cast<std::uint64_t>(bin_of(n.dot(m.mean), c.offset_bin_m)) & 0xffffffffffull;
  return static_cast<long long>((bd << 17) | (kind << 16) | (b1 << 8) | b2);
}

void balance_planes(std::vector<Association>& assoc, const std::vector<Surfel>& model_surfels,
                    const PlaneBalanceConfig& c) {
  if (!(c.exponent > 0.0) || assoc.empty()) return;
  std::vector<long long> bins(assoc.size());
  std::unordered_map<long long, double> weight_of;
  for (std::size_t i = 0; i < assoc.size(); ++i) {
    bins[i] = plane_bin(model_surfels[assoc[i].model], c);
    if (bins[i] >= 0) weight_of[bins[i]] += assoc[i].weight;
  }
  if (weight_of.empty()) return;
  double total = 0.0;
  for (const auto& [bin, w] : weight_of) total += w;
  const double mean = total / static_cast<double>(weight_of.size());
  for (std::size_t i = 0; i < assoc.size(); ++i)
    if (bins[i] >= 0) assoc[i].weight *= std::pow(mean / weight_of[bins[i]], c.exponent);
}

}  // namespace georeg::surfel
