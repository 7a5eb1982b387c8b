#pragma once
// Per-floor top views of a navigation map as SVG, with routes drawn on them.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "munes/voxel/navigation_map.hpp"

namespace munes::voxel {

using Polyline = std::vector<Eigen::Vector3d>;

/// SVG of floor index f: floor voxels grey, stairs orange, elevator shafts
/// blue, and the parts of the routes that lie between this floor and the next in red.
std::string floor_svg(const NavigationMap& map, int f, const std::vector<Polyline>& routes);

/// Writes DIR/floor_<number>.svg for every floor (each via a temporary name
/// and a rename); returns the paths. Throws InputError if DIR cannot be written.
std::vector<std::string> write_floor_svgs(const NavigationMap& map, const std::string& dir,
                                          const std::vector<Polyline>& routes);

}  // namespace munes::voxel
