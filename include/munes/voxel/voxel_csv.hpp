#pragma once
// The plain voxel list: a CSV with the header `x,y,z,kind`, integer voxel
// indices and kind floor|stairs|elevator, so any map can be planned on.
#include <iosfwd>
#include <string>

#include "munes/voxel/navigation_map.hpp"

namespace munes::voxel {

/// Reads a voxel CSV; throws munes::InputError naming the file and line on bad input.
NavigationMap read_voxel_csv(const std::string& path, VoxelSize size);
NavigationMap parse_voxel_csv(std::istream& in, VoxelSize size, const std::string& source);

/// Writes the map's voxels as a voxel CSV (elevator current floors are not part of it).
void write_voxel_csv(std::ostream& out, const NavigationMap& map);

}  // namespace munes::voxel
