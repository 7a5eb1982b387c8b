#pragma once
// A sparse set of voxels keyed by integer (x, y, z) index with O(1) look-up.
// The authors' planner scanned every voxel for each neighbour check; this is
// the replacement: open addressing with linear probing over packed keys.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace munes::voxel {

/// Integer voxel index; metric position = index * voxel size per axis.
struct VoxelIndex {
  int x = 0;
  int y = 0;
  int z = 0;
  bool operator==(const VoxelIndex&) const = default;
};

/// Maps voxel indices (each axis within +-2^20) to non-negative int32 values.
class VoxelHashMap {
 public:
  static constexpr int kAxisLimit = 1 << 20;

  /// Prepares room for n keys without rehashing.
  void reserve(std::size_t n);
  /// Inserts key -> value; returns false (and changes nothing) if key is present.
  /// Throws munes::InputError when an axis is outside +-kAxisLimit.
  bool insert(VoxelIndex key, std::int32_t value);
  /// The value stored for key, or -1.
  std::int32_t find(VoxelIndex key) const;
  bool contains(VoxelIndex key) const { return find(key) >= 0; }
  std::size_t size() const { return count_; }

 private:
  static std::uint64_t pack(VoxelIndex v);
  void grow(std::size_t capacity);

  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> values_;
  std::size_t count_ = 0;
  std::uint64_t mask_ = 0;
};

}  // namespace munes::voxel
