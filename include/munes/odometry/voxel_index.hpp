#pragma once
// Integer voxel coordinates and a flat open-addressing table from voxel to a
// slot number. std::unordered_map allocates a node per entry; this table is
// two arrays, which keeps neighbour look-ups (the inner loop of
// registration) to one or two cache lines.
#include <Eigen/Core>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace munes::odometry {

using VoxelCoord = Eigen::Vector3i;

inline VoxelCoord voxel_of(const Eigen::Vector3d& p, double inverse_size) {
  return {static_cast<int>(std::floor(p.x() * inverse_size)),
          static_cast<int>(std::floor(p.y() * inverse_size)),
          static_cast<int>(std::floor(p.z() * inverse_size))};
}

/// 21 bits a coordinate: +-2^20 voxels, far beyond any building.
inline std::uint64_t pack_voxel(const VoxelCoord& v) {
  constexpr std::uint64_t kMask = (1u << 21) - 1;
  constexpr int kOffset = 1 << 20;
  return ((static_cast<std::uint64_t>(v.x() + kOffset) & kMask) << 42) |
         ((static_cast<std::uint64_t>(v.y() + kOffset) & kMask) << 21) |
         (static_cast<std::uint64_t>(v.z() + kOffset) & kMask);
}

class VoxelIndex {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  /// Slot of a voxel or kNone.
  std::uint32_t find(std::uint64_t key) const {
    if (keys_.empty()) return kNone;
    for (std::size_t i = home(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kEmpty) return kNone;
    }
  }

  /// Slot of a voxel, inserting `value` when it is new; `inserted` tells which.
  std::uint32_t insert(std::uint64_t key, std::uint32_t value, bool* inserted = nullptr) {
    if ((size_ + 1) * 2 > keys_.size()) grow();
    for (std::size_t i = home(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) {
        if (inserted) *inserted = false;
        return values_[i];
      }
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        values_[i] = value;
        ++size_;
        if (inserted) *inserted = true;
        return value;
      }
    }
  }

  void clear() {
    keys_.assign(keys_.size(), kEmpty);
    size_ = 0;
  }
  void reserve(std::size_t n) {
    while (keys_.size() < 2 * n) grow();
  }
  std::size_t size() const { return size_; }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // pack_voxel never makes it

  // Fibonacci hashing: the product's top bits depend on every bit of the
  // key. Its middle bits (as this took before) do not depend on x, packed
  // highest: a row of voxels along x shared one home slot, and linear
  // probing walked the row (a sixth of the plane look-up's time).
  std::size_t home(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void grow() {
    std::vector<std::uint64_t> old_keys = std::move(keys_);
    std::vector<std::uint32_t> old_values = std::move(values_);
    const std::size_t capacity = old_keys.empty() ? 1024 : old_keys.size() * 2;
    keys_.assign(capacity, kEmpty);
    values_.assign(capacity, kNone);
    mask_ = capacity - 1;
    shift_ = 64 - std::countr_zero(capacity);
    size_ = 0;
    for (std::size_t i = 0; i < old_keys.size(); ++i)
      if (old_keys[i] != kEmpty) insert(old_keys[i], old_values[i]);
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0;
  int shift_ = 64;  ///< 64 - log2(capacity)
  std::size_t size_ = 0;
};

}  // namespace munes::odometry
