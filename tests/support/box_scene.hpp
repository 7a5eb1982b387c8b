#pragma once
// A single-floor box of x by y metres (3 m storey, 0.2 m slab), nothing in
// it: rooms, corridors and lift cars for the odometry tests.
#include <string>

#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/raycast.hpp"

namespace munes::test {

inline sim::RayCaster box_scene(double x, double y, double wall_thickness) {
  return sim::RayCaster(
      sim::build_geometry(sim::parse_building_yaml(
                              "name: box\n"
                              "floors: {count: 1, lowest: 0, height: 3.0, slab_thickness: 0.2}\n"
                              "footprint: [0, 0, " +
                                  std::to_string(x) + ", " + std::to_string(y) +
                                  "]\nwall_thickness: " + std::to_string(wall_thickness) + "\n",
                              "box test"))
          .solids);
}

}  // namespace munes::test
