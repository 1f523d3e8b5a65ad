#include "georeg/filter/voxel_hash.h"

#include <algorithm>
#include <bit>

namespace georeg::filter {

namespace {
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // never a packed key (top bit unused)

}  // namespace

// Fibonacci hashing of the (x, y) column (the top bits of column * 2^64/phi
// depend on every bit), plus z: the voxels of one column sit in neighbouring
// slots, so the 3x3x3 block lookups touch few cache lines.
std::uint64_t VoxelHash::home(std::uint64_t key) const {
  const std::uint64_t column = key >> kVoxelKeyBits;
  return (((column * 0x9e3779b97f4a7c15ULL) >> shift_) + key) & mask_;
}

VoxelHash::VoxelHash(std::size_t expected) {
  const std::size_t cap = std::bit_ceil(std::max<std::size_t>(16, 2 * expected));
  slots_.assign(cap, Slot{kEmpty, kNone});
  mask_ = cap - 1;
  shift_ = 64 - std::countr_zero(cap);
  keys_.reserve(expected);
}

std::int32_t VoxelHash::insert(std::uint64_t key) {
  if (2 * (keys_.size() + 1) > slots_.size()) grow();
  for (std::uint64_t s = home(key);; s = (s + 1) & mask_) {
    Slot& slot = slots_[s];
    if (slot.key == key) return slot.index;
    if (slot.key == kEmpty) {
      slot = Slot{key, static_cast<std::int32_t>(keys_.size())};
      keys_.push_back(key);
      return slot.index;
    }
  }
}

std::int32_t VoxelHash::find(std::uint64_t key) const {
  for (std::uint64_t s = home(key);; s = (s + 1) & mask_) {
    const Slot& slot = slots_[s];
    if (slot.key == key) return slot.index;
    if (slot.key == kEmpty) return kNone;
  }
}

void VoxelHash::grow() {
  const std::size_t cap = 2 * slots_.size();
  slots_.assign(cap, Slot{kEmpty, kNone});
  mask_ = cap - 1;
  shift_ = 64 - std::countr_zero(cap);
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    std::uint64_t s = home(keys_[i]);
    while (slots_[s].key != kEmpty) s = (s + 1) & mask_;
    slots_[s] = Slot{keys_[i], static_cast<std::int32_t>(i)};
  }
}

}  // namespace georeg::filter
