#pragma once
// A small open-addressing hash from integer voxel coordinates to dense voxel
// indices 0..n-1 (in order of first insertion, so results are deterministic).
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace georeg::filter {

inline constexpr int kVoxelKeyBits = 21;
inline constexpr std::int32_t kVoxelKeyBias = 1 << (kVoxelKeyBits - 1);

/// True when every coordinate of v fits voxel_key() (within +-2^20).
inline bool voxel_coord_in_range(const Eigen::Vector3i& v) {
  return (v.array() >= -kVoxelKeyBias).all() && (v.array() < kVoxelKeyBias).all();
}
/// Packs integer voxel coordinates (each within +-2^20) into one 64-bit key.
inline std::uint64_t voxel_key(const Eigen::Vector3i& v) {
  constexpr std::uint64_t mask = (std::uint64_t{1} << kVoxelKeyBits) - 1;
  const auto f = [](int c) { return static_cast<std::uint64_t>(c + kVoxelKeyBias) & mask; };
  return (f(v.x()) << (2 * kVoxelKeyBits)) | (f(v.y()) << kVoxelKeyBits) | f(v.z());
}
/// Integer voxel coordinates of p for voxels of edge 1 / inv_voxel_m.
inline Eigen::Vector3i voxel_coord(const Eigen::Vector3f& p, float inv_voxel_m) {
  return (p * inv_voxel_m).array().floor().cast<int>();
}

class VoxelHash {
 public:
  static constexpr std::int32_t kNone = -1;

  /// Prepares for about `expected` voxels.
  explicit VoxelHash(std::size_t expected = 0);
  /// Index of `key`, inserting it (with the next dense index) when new.
  std::int32_t insert(std::uint64_t key);
  /// Index of `key` or kNone.
  std::int32_t find(std::uint64_t key) const;
  std::size_t size() const { return keys_.size(); }
  /// Keys in index order.
  const std::vector<std::uint64_t>& keys() const { return keys_; }

 private:
  struct Slot {
    std::uint64_t key;
    std::int32_t index;
  };
  void grow();
  std::uint64_t home(std::uint64_t key) const;
  std::vector<Slot> slots_;
  std::vector<std::uint64_t> keys_;
  std::uint64_t mask_ = 0;
  int shift_ = 64;
};

}  // namespace georeg::filter
