#include "georeg/odometry/voxel_grid.h"

#include <tbb/parallel_invoke.h>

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

/// Open addressing with linear probing, at most half full (a scan of 131 k
/// points: ~10x faster than std::unordered_set, which allocates per voxel).
class VoxelKeyTable {
 public:
  explicit VoxelKeyTable(std::size_t points) {
    std::size_t capacity = 64;
    while (capacity < 2 * points) capacity *= 2;
    slots_.assign(capacity, kEmptySlot);
    mask_ = capacity - 1;
  }
  /// True when the key was new.
  bool insert(std::uint64_t key) {
    std::uint64_t h = mix(key) & mask_;
    while (slots_[h] != kEmptySlot && slots_[h] != key) h = (h + 1) & mask_;
    if (slots_[h] == key) return false;
    slots_[h] = key;
    return true;
  }
  bool contains(std::uint64_t key) const {
    std::uint64_t h = mix(key) & mask_;
    while (slots_[h] != kEmptySlot && slots_[h] != key) h = (h + 1) & mask_;
    return slots_[h] == key;
  }

 private:
  std::vector<std::uint64_t> slots_;
  std::uint64_t mask_ = 0;
};

/// First point per voxel among points [begin, end), ascending.
std::vector<std::size_t> voxel_first_per_voxel(const std::vector<Eigen::Vector3f>& points, std::size_t begin,
                                               std::size_t end, double inv, VoxelKeyTable& table) {
  std::vector<std::size_t> kept;
  for (std::size_t i = begin; i < end; ++i) {
    std::uint64_t key;
    if (!points[i].allFinite() || !pack(points[i], inv, key)) continue;
    if (table.insert(key)) kept.push_back(i);
  }
  return kept;
}

/// Clouds of at least this many points are hashed as two halves in parallel;
/// the second half's voxels already seen in the first are dropped after, so
/// the kept indices are the same as one sequential pass.
constexpr std::size_t kVoxelParallelMinPoints = 20000;

}  // namespace

std::vector<std::size_t> voxel_downsample_indices(const std::vector<Eigen::Vector3f>& points,
                                                  double voxel_m) {
  if (!(voxel_m > 0.0)) {
    std::vector<std::size_t> kept;
    kept.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].allFinite()) kept.push_back(i);
    return kept;
  }
  const double inv = 1.0 / voxel_m;
  const std::size_t n = points.size();
  if (n < kVoxelParallelMinPoints) {
    VoxelKeyTable table(n);
    return voxel_first_per_voxel(points, 0, n, inv, table);
  }
  const std::size_t mid = n / 2;
  VoxelKeyTable first(mid), second(n - mid);
  std::vector<std::size_t> kept, kept_second;
  tbb::parallel_invoke([&] { kept = voxel_first_per_voxel(points, 0, mid, inv, first); },
                       [&] { kept_second = voxel_first_per_voxel(points, mid, n, inv, second); });
  for (const std::size_t i : kept_second) {
    std::uint64_t key = 0;
    if (pack(points[i], inv, key) && !first.contains(key)) kept.push_back(i);  // packs: it was kept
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
