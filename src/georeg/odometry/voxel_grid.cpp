#include "georeg/odometry/voxel_grid.h"

#include <cmath>
#include <cstdint>

namespace georeg::odometry {
namespace {

/// splitmix64 finaliser: the packed key has structure in its low bits.
std::uint64_t mix(std::uint64_t k) {
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  k ^= k >> 31;
  return k;
}

/// Packed keys use 63 bits, so all ones is free to mark an empty slot.
constexpr std::uint64_t kEmptySlot = ~std::uint64_t{0};

// 21 bits per axis (±2^20 voxels): at 5 cm voxels that is ±52 km around the frame origin.
constexpr std::int64_t kAxisRange = std::int64_t{1} << 20;

bool pack(const Eigen::Vector3f& p, double inv, std::uint64_t& key) {
  std::uint64_t k = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = std::floor(static_cast<double>(p[a]) * inv);
    if (!(c >= -static_cast<double>(kAxisRange) && c < static_cast<double>(kAxisRange))) return false;
    const auto u = static_cast<std::uint64_t>(static_cast<std::int64_t>(c) + kAxisRange);
    k = (k << 21) | u;
  }
  key = k;
  return true;
}

}  // namespace

std::vector<std::size_t> voxel_downsample_indices(const std::vector<Eigen::Vector3f>& points,
                                                  double voxel_m) {
  std::vector<std::size_t> kept;
  if (!(voxel_m > 0.0)) {
    kept.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].allFinite()) kept.push_back(i);
    return kept;
  }
  const double inv = 1.0 / voxel_m;
  // Open addressing with linear probing, at most half full (a scan of 131 k
  // points: ~10x faster than std::unordered_set, which allocates per voxel).
  std::size_t capacity = 64;
  while (capacity < 2 * points.size()) capacity *= 2;
  std::vector<std::uint64_t> slots(capacity, kEmptySlot);
  const std::uint64_t mask = capacity - 1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint64_t key;
    if (!points[i].allFinite() || !pack(points[i], inv, key)) continue;
    std::uint64_t h = mix(key) & mask;
    while (slots[h] != kEmptySlot && slots[h] != key) h = (h + 1) & mask;
    if (slots[h] == kEmptySlot) {
      slots[h] = key;
      kept.push_back(i);
    }
  }
  return kept;
}

std::vector<Eigen::Vector3f> voxel_downsample(const std::vector<Eigen::Vector3f>& points,
                                              double voxel_m) {
  const auto idx = voxel_downsample_indices(points, voxel_m);
  std::vector<Eigen::Vector3f> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(points[i]);
  return out;
}

}  // namespace georeg::odometry
