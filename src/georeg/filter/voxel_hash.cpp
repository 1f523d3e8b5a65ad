#include "georeg/filter/voxel_hash.h"

#include <bit>
#include <cmath>

namespace georeg::filter {

namespace {
constexpr int kBits = 21;
constexpr std::int32_t kBias = 1 << (kBits - 1);
constexpr std::uint64_t kFieldMask = (std::uint64_t{1} << kBits) - 1;
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // never a packed key (top bit unused)

std::uint64_t mix(std::uint64_t k) {  // splitmix64 finaliser
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  return k ^ (k >> 31);
}
}  // namespace

bool voxel_coord_in_range(const Eigen::Vector3i& v) {
  return (v.array() >= -kBias).all() && (v.array() < kBias).all();
}

std::uint64_t voxel_key(const Eigen::Vector3i& v) {
  const auto f = [](int c) { return static_cast<std::uint64_t>(c + kBias) & kFieldMask; };
  return (f(v.x()) << (2 * kBits)) | (f(v.y()) << kBits) | f(v.z());
}

Eigen::Vector3i voxel_coord(const Eigen::Vector3f& p, float inv_voxel_m) {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() * inv_voxel_m)),
                         static_cast<int>(std::floor(p.y() * inv_voxel_m)),
                         static_cast<int>(std::floor(p.z() * inv_voxel_m)));
}

VoxelHash::VoxelHash(std::size_t expected) {
  const std::size_t cap = std::bit_ceil(std::max<std::size_t>(16, 2 * expected));
  slot_key_.assign(cap, kEmpty);
  slot_index_.assign(cap, kNone);
  mask_ = cap - 1;
  keys_.reserve(expected);
}

std::int32_t VoxelHash::insert(std::uint64_t key) {
  if (2 * (keys_.size() + 1) > slot_key_.size()) grow();
  for (std::uint64_t s = mix(key) & mask_;; s = (s + 1) & mask_) {
    if (slot_key_[s] == key) return slot_index_[s];
    if (slot_key_[s] == kEmpty) {
      slot_key_[s] = key;
      slot_index_[s] = static_cast<std::int32_t>(keys_.size());
      keys_.push_back(key);
      return slot_index_[s];
    }
  }
}

std::int32_t VoxelHash::find(std::uint64_t key) const {
  for (std::uint64_t s = mix(key) & mask_;; s = (s + 1) & mask_) {
    if (slot_key_[s] == key) return slot_index_[s];
    if (slot_key_[s] == kEmpty) return kNone;
  }
}

void VoxelHash::grow() {
  const std::size_t cap = 2 * slot_key_.size();
  slot_key_.assign(cap, kEmpty);
  slot_index_.assign(cap, kNone);
  mask_ = cap - 1;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    std::uint64_t s = mix(keys_[i]) & mask_;
    while (slot_key_[s] != kEmpty) s = (s + 1) & mask_;
    slot_key_[s] = keys_[i];
    slot_index_[s] = static_cast<std::int32_t>(i);
  }
}

}  // namespace georeg::filter
