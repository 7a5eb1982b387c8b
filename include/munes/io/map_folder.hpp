#pragma once
// The map folder: what a multifloor map is on disk, read by the voxelizer
// and the planner. Written by `munes simulate --map-out` (true poses) and by
// the mapping pipeline.
//
//   map.pcd, ground.pcd   fields x y z intensity ring floor (binary PCD)
//   trajectory.tum        keyframe poses
//   transitions.json      [{t_start, t_end, from_floor, to_floor, dz_m, kind}]
//   elevators.json        [{id, x, y, z_min, z_max, floors_served}]
//   floors.json           [{index, altitude_m}], altitudes relative to the start floor
#include <cstdint>
#include <string>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::io {

struct MapPoint {
  float x = 0, y = 0, z = 0, intensity = 0;
  std::uint16_t ring = 0;
  std::int32_t floor = 0;
};

struct MapTransition {
  double t_start = 0, t_end = 0;
  int from_floor = 0, to_floor = 0;
  double dz_m = 0;
  std::string kind;  ///< stairs | elevator
};

struct MapElevator {
  std::string id;
  double x = 0, y = 0, z_min = 0, z_max = 0;
  std::vector<int> floors_served;
};

struct MapFloor {
  int index = 0;
  double altitude_m = 0;
};

struct MapFolder {
  std::vector<MapPoint> map;
  std::vector<MapPoint> ground;
  std::vector<StampedPose> trajectory;
  std::vector<MapTransition> transitions;
  std::vector<MapElevator> elevators;
  std::vector<MapFloor> floors;
};

/// Writes every file atomically; creates the folder.
void write_map_folder(const std::string& dir, const MapFolder& map);
/// Reads a map folder; InputError names the missing or malformed file.
MapFolder read_map_folder(const std::string& dir);

}  // namespace munes::io
