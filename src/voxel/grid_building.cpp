#include "munes/voxel/grid_building.hpp"

#include <algorithm>

#include "munes/core/error.hpp"

namespace munes::voxel {

NavigationMap make_grid_building(const GridBuildingSpec& spec) {
  if (spec.floors < 1 || spec.size_x < 1 || spec.size_y < 1 || spec.floor_height < 2)
    throw InputError(
        "grid building needs at least one floor, a positive size and floor height >= 2");
  const int nx = spec.size_x, ny = spec.size_y;
  // Per floor cell: 0 solid, 1 floor; stairwells and shafts are cut out of every floor.
  std::vector<std::vector<char>> free(spec.floors, std::vector<char>(nx * ny, 1));
  auto cut = [&](int f, int x, int y) {
    if (x >= 0 && x < nx && y >= 0 && y < ny) free[f][y * nx + x] = 0;
  };
  for (const auto& w : spec.walls) {
    const int last = w.last_floor < 0 ? spec.floors - 1 : std::min(w.last_floor, spec.floors - 1);
    for (int f = std::max(0, w.first_floor); f <= last; ++f)
      for (int y = w.y0; y <= w.y1; ++y)
        for (int x = w.x0; x <= w.x1; ++x) cut(f, x, y);
  }
  std::vector<std::pair<VoxelIndex, VoxelKind>> voxels;
  const int h = spec.floor_height;
  for (const auto& s : spec.stairs) {
    const int step = s.towards_minus_x ? -1 : 1;
    for (int f = 0; f < spec.floors; ++f)
      for (int i = 1; i < h; ++i)
        for (int w = 0; w < s.width; ++w) {
          cut(f, s.x + step * i, s.y + w);
          if (f + 1 < spec.floors)
            voxels.push_back({{s.x + step * i, s.y + w, f * h + i}, VoxelKind::kStairs});
        }
  }
  for (const auto& e : spec.elevators) {
    for (int f = 0; f < spec.floors; ++f) cut(f, e.x, e.y);
    for (int z = 0; z <= (spec.floors - 1) * h; ++z)
      voxels.push_back({{e.x, e.y, z}, VoxelKind::kElevator});
  }
  for (int f = 0; f < spec.floors; ++f)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (free[f][y * nx + x]) voxels.push_back({{x, y, f * h}, VoxelKind::kFloor});
  return NavigationMap::from_voxels(voxels, spec.voxel_size);
}

}  // namespace munes::voxel
