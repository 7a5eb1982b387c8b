#pragma once
// The navigation map of a simulator building spec: free floor voxels from the
// footprint minus solids at standing height (with a robot-radius clearance),
// stairs as voxels along the flights' walking surface, elevators as vertical
// stacks at the car centre.
#include "munes/sim/building.hpp"
#include "munes/voxel/navigation_map.hpp"

namespace munes::voxel {

struct RasterOptions {
  /// Horizontal voxel size [m]. The vertical size is the nearest that divides
  /// the floor height (3.64 m -> 7 x 0.52 m), so every floor sits on a voxel level.
  double voxel_size = 0.5;
  double robot_radius = 0.3;     // clearance kept from solids [m]
  double standing_height = 1.5;  // solids between the floor and this height block a voxel [m]
};

/// Floors keep the spec's numbers (lowest_floor), elevators its names and initial floors.
/// Doors of rooms, stairwells and lifts are kept open even when the clearance would close them.
NavigationMap rasterize_building(const sim::BuildingSpec& spec, const RasterOptions& options = {});

}  // namespace munes::voxel
