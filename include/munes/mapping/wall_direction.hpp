#pragma once
// The direction the walls around the robot run in, modulo 90 deg. The walls
// of a building run in a few directions, the same on every floor (they stand
// on one structure: columns, shafts, stairwells), so the walls' direction in
// the odometry's local map tells its heading error up to quarter turns: a
// slow drift of the heading shows as walls turning with it.
#include <Eigen/Geometry>

#include "munes/odometry/local_map.hpp"

namespace munes::mapping {

struct WallDirectionConfig {
  double band_m = 1.5;         ///< planes within this of the sensor's height
  double max_range_m = 15.0;   ///< and this far from it, horizontally
  double max_normal_z = 0.1;   ///< a wall's normal is horizontal within ~6 deg
  double window_deg = 2.0;     ///< the peak's half width
  int min_support = 200;       ///< plane points in the peak
  double min_strength = 0.35;  ///< share of all the wall points in the peak
};

struct WallDirection {
  bool valid = false;
  double angle_rad = 0;  ///< of the walls' normals modulo 90 deg, in [0, pi/2), map frame
  double strength = 0;   ///< share of the wall points within the peak
  int support = 0;       ///< their number
};

/// The planes' horizontal normals near `sensor`, binned by direction modulo
/// 90 deg (0.5 deg bins); the peak, refined by the circular mean within
/// `window_deg`.
WallDirection wall_direction(const odometry::LocalMap& map, const Eigen::Vector3d& sensor,
                             const WallDirectionConfig& config = {});

/// a - b modulo 90 deg, in [-45, 45) deg [rad].
double quarter_turn_difference(double a, double b);

}  // namespace munes::mapping
