#pragma once
// The local map's defaults (points 0.15 m apart, averaged over views, 0.2 m
// plane fits) suit a map that many scans fill: one scan's rings are too
// sparse for 0.2 m fits at that spacing. Tests that register to a map built
// from a single view use the spacing and fit radius a single view needs
// (averaging stays on).
#include "munes/odometry/local_map.hpp"

namespace munes::test {

inline odometry::LocalMapConfig one_view_map_config() {
  odometry::LocalMapConfig config;
  config.min_point_spacing = 0.1;
  config.normal_radius = 0.3;
  return config;
}

}  // namespace munes::test
