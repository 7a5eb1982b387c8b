#include "munes/voxel/voxel_hash_map.hpp"

#include <string>

#include "munes/core/error.hpp"

namespace munes::voxel {
namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

// splitmix64 finaliser: packed keys of neighbouring voxels differ in few bits.
std::uint64_t mix(std::uint64_t k) {
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  return k ^ (k >> 31);
}

}  // namespace

std::uint64_t VoxelHashMap::pack(VoxelIndex v) {
  constexpr std::uint64_t bits = 21;
  constexpr std::uint64_t field = (std::uint64_t{1} << bits) - 1;
  auto biased = [](int a) { return static_cast<std::uint64_t>(a + kAxisLimit) & field; };
  return (biased(v.x) << (2 * bits)) | (biased(v.y) << bits) | biased(v.z);
}

void VoxelHashMap::reserve(std::size_t n) {
  std::size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;  // load factor at most 1/2
  if (capacity > keys_.size()) grow(capacity);
}

void VoxelHashMap::grow(std::size_t capacity) {
  std::vector<std::uint64_t> old_keys = std::move(keys_);
  std::vector<std::int32_t> old_values = std::move(values_);
  keys_.assign(capacity, kEmpty);
  values_.assign(capacity, -1);
  mask_ = capacity - 1;
  for (std::size_t i = 0; i < old_keys.size(); ++i) {
    if (old_keys[i] == kEmpty) continue;
    std::uint64_t slot = mix(old_keys[i]) & mask_;
    while (keys_[slot] != kEmpty) slot = (slot + 1) & mask_;
    keys_[slot] = old_keys[i];
    values_[slot] = old_values[i];
  }
}

bool VoxelHashMap::insert(VoxelIndex key, std::int32_t value) {
  for (int a : {key.x, key.y, key.z})
    if (a <= -kAxisLimit || a >= kAxisLimit)
      throw InputError("voxel index " + std::to_string(key.x) + "," + std::to_string(key.y) + "," +
                       std::to_string(key.z) + " is outside +-" + std::to_string(kAxisLimit));
  if (2 * (count_ + 1) > keys_.size()) grow(keys_.empty() ? 16 : 2 * keys_.size());
  const std::uint64_t packed = pack(key);
  std::uint64_t slot = mix(packed) & mask_;
  while (keys_[slot] != kEmpty) {
    if (keys_[slot] == packed) return false;
    slot = (slot + 1) & mask_;
  }
  keys_[slot] = packed;
  values_[slot] = value;
  ++count_;
  return true;
}

std::int32_t VoxelHashMap::find(VoxelIndex key) const {
  if (count_ == 0) return -1;
  for (int a : {key.x, key.y, key.z})
    if (a <= -kAxisLimit || a >= kAxisLimit) return -1;
  const std::uint64_t packed = pack(key);
  std::uint64_t slot = mix(packed) & mask_;
  while (keys_[slot] != kEmpty) {
    if (keys_[slot] == packed) return values_[slot];
    slot = (slot + 1) & mask_;
  }
  return -1;
}

}  // namespace munes::voxel
