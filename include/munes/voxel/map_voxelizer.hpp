#pragma once
// The navigation map of a map folder (what `munes map` and `munes simulate
// --map-out` write): floor voxels from the ground rings' points at each
// floor's level, minus cells within the robot radius of obstacles; stairs
// along the path the robot walked in each stairs transition; elevators as
// vertical stacks from elevators.json.
#include <string>

#include "munes/io/map_folder.hpp"
#include "munes/voxel/navigation_map.hpp"

namespace munes::voxel {

struct MapVoxelizerOptions {
  /// Horizontal voxel size [m]. The vertical size is the nearest that divides
  /// the mean floor spacing (3.64 m -> 7 x 0.52 m), so floors sit on voxel levels.
  double voxel_size = 0.5;
  int max_ground_ring = 4;         // rings 0..this are ground channels (the paper's 4)
  double robot_radius = 0.3;       // clearance kept from obstacles [m]
  double ground_tolerance = 0.1;   // a ground point this close to a floor level is floor [m]
  double obstacle_low = 0.1;       // points this high above a floor level block it ...
  double obstacle_high = 1.8;      // ... up to this height [m]
  int min_ground_points = 2;       // per voxel, to count it as observed floor
  int min_obstacle_points = 2;     // per 0.1 m column, so a lone noisy return blocks nothing
  int stairs_per_level = 5;        // N_z: stairs voxels kept per z level by point count (paper)
  double stairs_half_width = 0.5;  // stairs voxels kept this far either side of the walked path [m]
};

/// Floors keep the map's labels (floors.json, the points' floor field): the
/// lowest becomes lowest_floor(); labels must be consecutive. Elevators keep
/// their ids; their cars wait on their lowest floor. Throws InputError when
/// the folder gives no floor.
NavigationMap voxelize_map_folder(const io::MapFolder& folder,
                                  const MapVoxelizerOptions& options = {});

/// Reads DIR (io::read_map_folder) and voxelizes it.
NavigationMap read_map_navigation(const std::string& dir, const MapVoxelizerOptions& options = {});

}  // namespace munes::voxel
