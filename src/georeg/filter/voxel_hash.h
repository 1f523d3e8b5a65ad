#pragma once
// A small open-addressing hash from integer voxel coordinates to dense voxel
// indices 0..n-1 (in order of first insertion, so results are deterministic).
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace georeg::filter {

/// Packs integer voxel coordinates (each within +-2^20) into one 64-bit key.
std::uint64_t voxel_key(const Eigen::Vector3i& v);
/// Integer voxel coordinates of p for voxels of edge `voxel_m` (> 0).
Eigen::Vector3i voxel_coord(const Eigen::Vector3f& p, float inv_voxel_m);
/// True when every coordinate of v fits voxel_key().
bool voxel_coord_in_range(const Eigen::Vector3i& v);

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
  void grow();
  std::vector<std::uint64_t> slot_key_;
  std::vector<std::int32_t> slot_index_;
  std::vector<std::uint64_t> keys_;
  std::uint64_t mask_ = 0;
};

}  // namespace georeg::filter
