#pragma once
// One 64-bit key per cube of a grid: 21 bits a coordinate (+-2^20 cubes, 52 km
// at 5 cm), for keeping one point per voxel in a hash set.
#include <cmath>
#include <cstdint>

namespace munes {

inline std::uint64_t voxel_key(double x, double y, double z, double size) {
  auto axis = [size](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / size)) + (1 << 20)) &
           0x1FFFFF;
  };
  return axis(x) | (axis(y) << 21) | (axis(z) << 42);
}

}  // namespace munes
