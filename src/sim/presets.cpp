// Built-in buildings. Each is a YAML spec, so it doubles as an example of the
// format (`munes simulate` writes the one it used as DIR/building.yaml).
#include <map>

#include "munes/core/error.hpp"
#include "munes/sim/building.hpp"

namespace munes::sim {

namespace {

// The paper's building 1: two floors 3.64 m apart (floors 1 and 2 as the
// paper numbers them), one stairwell, one elevator, offices on a corridor.
constexpr const char* kBuilding1 = R"(
name: building1
floors: {count: 2, lowest: 1, height: 3.64, slab_thickness: 0.2}
footprint: [0, 0, 40, 16]
wall_thickness: 0.2
spaces:
  - {name: corridor, kind: corridor, rect: [0.2, 6.0, 39.8, 10.0]}
  - {name: lift-lobby, kind: corridor, rect: [10.6, 0.2, 14.0, 3.8]}
  - {name: R01, kind: room, rect: [4.2, 0.2, 10.6, 6.0], doors: [{side: north, at: 2.5}]}
  - {name: R02, kind: room, rect: [14.0, 0.2, 24.0, 6.0], doors: [{side: north, at: 1.5}, {side: north, at: 8.0}]}
  - {name: R03, kind: room, rect: [24.0, 0.2, 32.0, 6.0], doors: [{side: north, at: 4.0}]}
  - {name: R04, kind: room, rect: [32.0, 0.2, 39.8, 6.0], doors: [{side: north, at: 1.0}]}
  - {name: R11, kind: room, rect: [0.2, 10.0, 10.0, 15.8], doors: [{side: south, at: 6.0}]}
  - {name: R12, kind: room, rect: [10.0, 10.0, 22.0, 15.8], doors: [{side: south, at: 2.0}, {side: south, at: 9.0}]}
  - {name: R13, kind: room, rect: [22.0, 10.0, 30.0, 15.8], doors: [{side: south, at: 3.0}]}
  - {name: R14, kind: room, rect: [30.0, 10.0, 39.8, 15.8], doors: [{side: south, at: 5.0}]}
clutter:
  - {name: pillar1, rect: [8.0, 9.6, 8.4, 10.0], height: 0}
  - {name: pillar2, rect: [16.0, 9.6, 16.4, 10.0], height: 0}
  - {name: pillar3, rect: [24.0, 9.6, 24.4, 10.0], height: 0}
  - {name: pillar4, rect: [32.0, 9.6, 32.4, 10.0], height: 0}
  - {name: bench, rect: [19.0, 6.0, 20.5, 6.45], height: 0.45}
  - {name: cabinet, rect: [27.0, 9.55, 28.2, 10.0], height: 1.2}
  - {name: table01, rect: [6.0, 2.0, 8.5, 3.5], height: 0.75}
  - {name: desk02a, rect: [15.0, 1.5, 17.0, 2.3], height: 0.75}
  - {name: desk02b, rect: [18.0, 1.5, 20.0, 2.3], height: 0.75}
  - {name: desk02c, rect: [15.0, 3.5, 17.0, 4.3], height: 0.75}
  - {name: desk02d, rect: [18.0, 3.5, 20.0, 4.3], height: 0.75, floors: [1]}
  - {name: shelf03, rect: [24.3, 0.4, 31.7, 0.9], height: 2.0}
  - {name: sofa04, rect: [35.0, 1.0, 38.5, 2.0], height: 0.8}
  - {name: boxes11, rect: [1.0, 13.0, 3.0, 15.0], height: 1.0}
  - {name: shelf12, rect: [10.4, 14.8, 14.0, 15.6], height: 1.8}
  - {name: table12, rect: [15.0, 12.0, 19.0, 13.5], height: 0.75}
  - {name: table13, rect: [24.0, 12.0, 27.0, 13.5], height: 0.75, floors: [2]}
  - {name: cabinet14, rect: [36.0, 14.5, 39.5, 15.6], height: 1.5}
stairwells:
  - {name: S1, rect: [1.0, 0.5, 3.6, 5.8], up: -y, rise: 0.17, tread: 0.28, floor_landing: 1.4}
elevators:
  - {name: E0, center: [12.3, 4.95], car: [1.6, 1.4], door: north, speed: 1.0, acceleration: 1.0, door_time: 2.5, initial_floor: 1}
)";

// Five identical floors: repeated structure, the hard case for loop closure.
constexpr const char* kTower5 = R"(
name: tower5
floors: {count: 5, lowest: 1, height: 3.64, slab_thickness: 0.2}
footprint: [0, 0, 30, 18]
wall_thickness: 0.2
spaces:
  - {name: corridor, kind: corridor, rect: [0.2, 7.0, 29.8, 11.0]}
  - {name: lift-lobby, kind: corridor, rect: [0.2, 0.2, 7.0, 4.8]}
  - {name: R01, kind: room, rect: [7.0, 0.2, 16.0, 7.0], doors: [{side: north, at: 2.0}]}
  - {name: R02, kind: room, rect: [16.0, 0.2, 25.8, 7.0], doors: [{side: north, at: 6.0}]}
  - {name: R11, kind: room, rect: [0.2, 11.0, 10.0, 17.8], doors: [{side: south, at: 4.0}]}
  - {name: R12, kind: room, rect: [10.0, 11.0, 20.0, 17.8], doors: [{side: south, at: 2.0}, {side: south, at: 7.0}]}
  - {name: R13, kind: room, rect: [20.0, 11.0, 29.8, 17.8], doors: [{side: south, at: 5.0}]}
clutter:
  - {name: pillar1, rect: [10.0, 10.6, 10.4, 11.0], height: 0}
  - {name: pillar2, rect: [20.0, 10.6, 20.4, 11.0], height: 0}
  - {name: planter, rect: [14.0, 7.0, 15.0, 7.5], height: 0.9}
  - {name: desk01, rect: [9.0, 2.0, 12.0, 3.0], height: 0.75}
  - {name: desk02, rect: [18.0, 2.0, 21.0, 3.0], height: 0.75}
  - {name: shelf02, rect: [16.3, 0.4, 25.5, 0.9], height: 2.0}
  - {name: table11, rect: [3.0, 13.0, 6.0, 15.0], height: 0.75}
  - {name: desk12, rect: [12.0, 14.0, 18.0, 15.0], height: 0.75}
  - {name: cabinet13, rect: [25.0, 16.5, 29.5, 17.6], height: 1.5}
stairwells:
  - {name: S1, rect: [26.2, 1.5, 28.8, 6.8], up: -y, rise: 0.17, tread: 0.28, floor_landing: 1.4}
elevators:
  - {name: E0, center: [4.0, 5.95], car: [1.6, 1.4], door: north, speed: 1.0, acceleration: 1.0, door_time: 2.5, initial_floor: 1}
)";

// Four floors with a basement (-1), a loop corridor around a central block,
// two elevators (E1 does not reach the basement) and two stairwells.
constexpr const char* kCampus = R"(
name: campus
floors: {count: 4, lowest: -1, height: 4.0, slab_thickness: 0.25}
footprint: [0, 0, 60, 36]
wall_thickness: 0.25
spaces:
  - {name: corridor-south, kind: corridor, rect: [0.25, 6.0, 59.75, 10.0]}
  - {name: corridor-north, kind: corridor, rect: [0.25, 26.0, 59.75, 30.0]}
  - {name: corridor-west, kind: corridor, rect: [4.0, 10.0, 8.0, 26.0]}
  - {name: corridor-east, kind: corridor, rect: [52.0, 10.0, 56.0, 26.0]}
  - {name: C1, kind: room, rect: [8.0, 10.0, 30.0, 18.0], doors: [{side: south, at: 5.0}, {side: west, at: 2.0}]}
  - {name: C2, kind: room, rect: [8.0, 18.0, 30.0, 26.0], doors: [{side: north, at: 10.0}]}
  - {name: C3, kind: room, rect: [30.0, 10.0, 52.0, 18.0], doors: [{side: south, at: 8.0}]}
  - {name: C4, kind: room, rect: [30.0, 18.0, 52.0, 26.0], doors: [{side: north, at: 6.0}, {side: east, at: 3.0}]}
  - {name: S01, kind: room, rect: [4.2, 0.25, 18.0, 6.0], doors: [{side: north, at: 3.0}]}
  - {name: S02, kind: room, rect: [22.0, 0.25, 40.0, 6.0], doors: [{side: north, at: 4.0}, {side: north, at: 14.0}]}
  - {name: S03, kind: room, rect: [40.0, 0.25, 59.75, 6.0], doors: [{side: north, at: 9.0}]}
  - {name: N01, kind: room, rect: [0.25, 30.0, 20.0, 35.75], doors: [{side: south, at: 8.0}]}
  - {name: N02, kind: room, rect: [20.0, 30.0, 38.6, 35.75], doors: [{side: south, at: 3.0}]}
  - {name: N03, kind: room, rect: [42.2, 30.0, 56.2, 35.75], doors: [{side: south, at: 5.0}]}
  - {name: W1, kind: room, rect: [0.25, 10.0, 4.0, 26.0], doors: [{side: east, at: 7.0}]}
  - {name: E1, kind: room, rect: [56.0, 10.0, 59.75, 26.0], doors: [{side: west, at: 9.0}]}
clutter:
  - {name: pillar-sw, rect: [8.0, 9.6, 8.4, 10.0], height: 0}
  - {name: pillar-se, rect: [51.6, 9.6, 52.0, 10.0], height: 0}
  - {name: pillar-nw, rect: [8.0, 26.0, 8.4, 26.4], height: 0}
  - {name: pillar-ne, rect: [51.6, 26.0, 52.0, 26.4], height: 0}
  - {name: bench-s, rect: [30.0, 6.0, 31.5, 6.45], height: 0.45}
  - {name: bench-n, rect: [25.0, 29.55, 26.5, 30.0], height: 0.45}
  - {name: kiosk, rect: [5.0, 17.0, 5.8, 18.5], height: 1.3}
  - {name: lab-bench1, rect: [12.0, 12.0, 26.0, 13.0], height: 0.9}
  - {name: lab-bench2, rect: [12.0, 15.0, 26.0, 16.0], height: 0.9, floors: [0, 1]}
  - {name: seats, rect: [12.0, 20.0, 26.0, 24.0], height: 0.5, floors: [0]}
  - {name: racks, rect: [34.0, 12.0, 48.0, 13.0], height: 2.0, floors: [-1]}
  - {name: tables-c4, rect: [34.0, 21.0, 48.0, 23.0], height: 0.75}
  - {name: desks-s02, rect: [25.0, 2.0, 37.0, 3.0], height: 0.75}
  - {name: shelf-n01, rect: [1.0, 34.6, 12.0, 35.5], height: 1.8}
stairwells:
  - {name: S1, rect: [1.0, 0.3, 3.6, 5.8], up: -y, rise: 0.17, tread: 0.28, floor_landing: 1.4}
  - {name: S2, rect: [56.4, 30.2, 59.0, 35.7], up: +y, rise: 0.17, tread: 0.28, floor_landing: 1.4, floors: [0, 1, 2]}
elevators:
  - {name: E0, center: [20.3, 4.95], car: [1.6, 1.4], door: north, speed: 1.0, acceleration: 1.0, door_time: 2.5, initial_floor: -1}
  - {name: E1, center: [40.4, 31.05], car: [1.6, 1.4], door: south, speed: 1.5, acceleration: 1.0, door_time: 2.5, floors: [0, 1, 2], initial_floor: 2}
)";

const std::map<std::string, const char*>& presets() {
  static const std::map<std::string, const char*> p{
      {"building1", kBuilding1}, {"tower5", kTower5}, {"campus", kCampus}};
  return p;
}

}  // namespace

std::vector<std::string> preset_names() { return {"building1", "tower5", "campus"}; }

BuildingSpec building_preset(const std::string& name) {
  auto it = presets().find(name);
  if (it == presets().end()) {
    std::string list;
    for (const auto& n : preset_names()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("unknown building preset '" + name + "' (presets: " + list +
                     "; or give a path to a YAML spec)");
  }
  return parse_building_yaml(it->second, "preset '" + name + "'");
}

}  // namespace munes::sim
