#pragma once
// The map's clouds from the keyframes at their optimised poses, and each
// floor's ground plane (its tilt and flatness).
#include <map>
#include <vector>

#include "munes/io/map_folder.hpp"
#include "munes/mapping/keyframe_store.hpp"

namespace munes::mapping {

struct AssembledClouds {
  std::vector<io::MapPoint> map, ground;
};

/// One point per `voxel_m` cube (the first keyframe's to reach it), each
/// with its keyframe's floor label; ground: rings 0..max_ground_ring.
AssembledClouds assemble_clouds(const std::vector<KeyframeRecord>& keyframes,
                                const std::vector<Eigen::Isometry3d>& poses,
                                const std::vector<int>& floor_labels, double voxel_m,
                                int max_ground_ring);

struct GroundPlane {
  std::size_t points = 0;
  double tilt_deg = 0;  ///< of the plane's normal against z
  double std_m = 0;     ///< of the points' distances to it
};

/// The plane through floor `label`'s ground points within `band_m` of
/// `ground_z` (least squares); no points: a zero plane.
GroundPlane fit_floor_plane(const std::vector<io::MapPoint>& ground, int label, double ground_z,
                            double band_m = 0.1);

}  // namespace munes::mapping
