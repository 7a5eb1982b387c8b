#pragma once
// The building spec of the simulator (YAML) and the solid geometry it makes.
//
// Frame: x east, y north, z up, metres. Floor i has its walking surface at
// z = i * floor_height (floor 0 at z = 0; basements have negative indices).
// Walls are axis aligned. Everything a ray can hit is an axis-aligned box.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace munes::sim {

/// Axis-aligned rectangle in the x-y plane.
struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double depth() const { return y1 - y0; }
  Eigen::Vector2d center() const { return {(x0 + x1) / 2, (y0 + y1) / 2}; }
  bool contains(const Eigen::Vector2d& p, double margin = 0) const {
    return p.x() >= x0 - margin && p.x() <= x1 + margin && p.y() >= y0 - margin &&
           p.y() <= y1 + margin;
  }
};

/// A door opening in a wall, `at` metres along the wall from its start.
struct DoorSpec {
  double at = 0;
  double width = 1.0;
  double height = 2.1;
};

/// Which floors an element exists on; empty means every floor.
using FloorSet = std::vector<int>;

struct WallSpec {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double thickness = 0.15;
  std::vector<DoorSpec> doors;
  FloorSet floors;
};

/// A room (walls on its boundary with the given doors) or a corridor (free
/// space, no walls of its own). Spaces are where scenario goals are drawn.
struct SpaceSpec {
  std::string name;
  std::string kind = "corridor";  ///< corridor | room
  Rect rect;
  /// Doors of a room: side (north|south|east|west) and offset along it.
  struct RoomDoor {
    std::string side = "south";
    double at = 0.5;
    double width = 1.0;
  };
  std::vector<RoomDoor> doors;
  FloorSet floors;
};

/// Furniture or a pillar: a box standing on the floor.
struct BoxSpec {
  std::string name;
  Rect rect;
  double height = 0.8;  ///< above the floor; <= 0 means floor to ceiling
  FloorSet floors;
};

/// Switchback stairs: from a floor landing at one end, flight A goes up in
/// direction `up` to a mid landing at the far end, flight B comes back on the
/// other half of the width to the next floor's landing. The door is in the
/// end wall at the floor landing.
struct StairwellSpec {
  std::string name;
  Rect rect;
  std::string up = "+x";       ///< +x | -x | +y | -y: direction of flight A
  double rise = 0.17;          ///< target step rise [m]; adjusted to divide the storey
  double tread = 0.28;         ///< [m]
  double floor_landing = 1.4;  ///< depth of the landing at each floor [m]
  double door_width = 1.0;
  FloorSet floors;  ///< floors it connects (consecutive); empty = all
};

struct ElevatorSpec {
  std::string name;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< car centre
  double car_width = 1.6;                            ///< along the door wall [m]
  double car_depth = 1.4;                            ///< [m]
  std::string door = "south";  ///< side of the car and shaft that has the doors
  double door_width = 1.0;
  double speed = 1.0;         ///< [m/s], paper's V_elv
  double acceleration = 1.0;  ///< [m/s^2]
  double door_time = 2.5;     ///< time to open or close [s]
  FloorSet floors;            ///< floors served; empty = all
  int initial_floor = 0;
};

struct BuildingSpec {
  std::string name = "building";
  int floor_count = 2;
  int lowest_floor = 0;
  double floor_height = 3.64;  ///< floor to floor [m], paper's building 1
  double slab_thickness = 0.2;
  double wall_thickness = 0.2;  ///< exterior walls
  Rect footprint{0, 0, 30, 20};
  std::vector<WallSpec> walls;
  std::vector<SpaceSpec> spaces;
  std::vector<BoxSpec> clutter;
  std::vector<StairwellSpec> stairwells;
  std::vector<ElevatorSpec> elevators;

  int highest_floor() const { return lowest_floor + floor_count - 1; }
  double floor_z(int floor) const { return floor * floor_height; }
  bool has_floor(int floor) const { return floor >= lowest_floor && floor <= highest_floor(); }
  /// Floors an element with this set exists on.
  std::vector<int> expand(const FloorSet& set) const;
};

/// Parses a building spec; InputError names the offending field.
BuildingSpec parse_building_yaml(const std::string& text, const std::string& source = "spec");
BuildingSpec load_building(const std::string& path);
/// Writes the spec back as YAML that parse_building_yaml reads.
std::string building_to_yaml(const BuildingSpec& spec);
/// Checks geometry (positive sizes, elements inside the footprint, floors
/// that exist); throws InputError naming the field.
void validate(const BuildingSpec& spec);

/// Built-in buildings: building1, tower5, campus.
std::vector<std::string> preset_names();
/// InputError listing the presets for an unknown name.
BuildingSpec building_preset(const std::string& name);
/// A preset name or a path to a YAML file.
BuildingSpec building_from_name_or_file(const std::string& name_or_path);

}  // namespace munes::sim
