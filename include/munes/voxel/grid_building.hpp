#pragma once
// A navigation map made by hand from a few numbers: rectangular floors,
// straight stair flights between every pair of floors, elevator shafts
// through all floors, and walls. For tests, benchmarks and examples that
// need a building without a building spec.
#include <vector>

#include "munes/voxel/navigation_map.hpp"

namespace munes::voxel {

struct GridBuildingSpec {
  int floors = 2;
  int size_x = 20;  // floor extent in voxels, indices 0 .. size - 1
  int size_y = 10;
  int floor_height = 4;  // voxels from one floor level to the next
  VoxelSize voxel_size{1.0, 1.0, 1.0};

  /// A flight rising one voxel per voxel along +x (or -x) from floor voxel
  /// (x, y) to floor voxel (x +- floor_height, y) of the floor above, width
  /// voxels wide in +y, repeated between every pair of floors. The floor
  /// under and over the flight is open (a stairwell).
  struct Stairs {
    int x = 0;
    int y = 0;
    int width = 1;
    bool towards_minus_x = false;
  };
  std::vector<Stairs> stairs;

  /// Elevator shafts at (x, y) serving every floor.
  struct Shaft {
    int x = 0;
    int y = 0;
  };
  std::vector<Shaft> elevators;

  /// Solid boxes [x0, x1] x [y0, y1] removed from floors first_floor..last_floor (-1 = top).
  struct Wall {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int first_floor = 0;
    int last_floor = -1;
  };
  std::vector<Wall> walls;
};

/// Throws munes::InputError when the spec leaves no floor voxel.
NavigationMap make_grid_building(const GridBuildingSpec& spec);

}  // namespace munes::voxel
