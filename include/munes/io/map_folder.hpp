#pragma once
// The map folder: what a multifloor map is on disk, read by the voxelizer
// and the planner. Written by `munes map` (the mapping pipeline) and by
// `munes simulate --map-out` (true poses). Frame of every pose and point:
// `map`, z up, the start keyframe's floor at the origin's level as mapped.
//
//   map.pcd, ground.pcd   fields x y z intensity ring floor (binary PCD)
//   trajectory.tum        every scan's sensor pose (the simulator: keyframes)
//   keyframes.tum         the keyframes' sensor poses
//   transitions.json      {format, transitions: [{t_start_s, t_end_s, from_floor, to_floor, dz_m,
//   kind}]} elevators.json        {format, frame, elevators: [{id, x_m, y_m, ..., floors_served,
//   doors_yaw_deg, floors: [{floor, ground_z_m, served, evidence}], rides}]} stairs.json {format,
//   frame, stairs: [{id, x_min_m, ..., floors, t_start_s, t_end_s}]} floors.json           {format,
//   floors: [{index, altitude_m, ground_z_m, keyframes, tilt_deg}]},
//                         altitude_m relative to the start floor (what `munes baro --floors` reads)
//   loops.json            {format, loops: [{t_query_s, t_match_s, distance, fitness, rms_m,
//                         yaw_deg, correction_m, accepted, reason}]}: every loop candidate
//                         and its verification (written by `munes map` when it searched)
//   altitude.csv          t_s,pressure_pa,altitude_m,floor: the altitude series the floors were
//                         found from (pressure empty when the LiDAR's z stood in for it)
//   summary.json          counts, timings, warnings (written by `munes map`)
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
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
  double t_start = 0, t_end = 0;  ///< [s]
  int from_floor = 0, to_floor = 0;
  double dz_m = 0;
  std::string kind;  ///< stairs | elevator
};

struct MapRide {
  double t_start = 0, t_end = 0;  ///< [s]
  int from_floor = 0, to_floor = 0;
};

/// How the map knows whether a lift stops at a floor.
///   ride      the robot rode the car from or to it
///   doors     landing doors seen in the shaft's door-side wall at its height
///   no_doors  that wall seen whole, without doors: the car passes (an express lift)
///   not_seen  the robot never saw that wall on this floor: not served, as far as the map knows
///   spec      the building's spec (the simulator's map at the true poses)
struct MapElevatorFloor {
  int floor = 0;
  double ground_z = 0;  ///< [m]
  std::string evidence;
  bool served() const { return evidence == "ride" || evidence == "doors" || evidence == "spec"; }
};

struct MapElevator {
  std::string id;
  double x = 0, y = 0;          ///< car centre [m]
  double z_min = 0, z_max = 0;  ///< ground of the lowest and highest floor served [m]
  std::vector<int> floors_served;
  std::vector<double> floor_z;  ///< ground z of each floor served [m]
  /// The car's footprint: width along the yaw direction, depth across [m]; 0 unknown.
  double width_m = 0, depth_m = 0, yaw_deg = 0;
  std::vector<MapRide> rides;
  /// Directions from the car centre out through its doors (map frame) [deg].
  std::vector<double> door_yaw_deg;
  /// Every floor of the map with what is known of a stop there (ascending);
  /// floors_served and floor_z are those served. Empty: floors_served alone.
  std::vector<MapElevatorFloor> floors;
};

struct MapStairs {
  std::string id;
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;  ///< footprint of the walked flights [m]
  int from_floor = 0, to_floor = 0;
  double t_start = 0, t_end = 0;  ///< [s] of the transition that walked them
};

/// A loop candidate and what its verification found.
struct MapLoop {
  double t_query = 0, t_match = 0;  ///< the two keyframes' stamps [s]
  /// Where the candidate came from: "position" (an older keyframe of the
  /// floor within the odometry's drift of the query's estimate) or
  /// "scan_context" (the descriptor, where the position found none).
  std::string source = "scan_context";
  /// The odometry's possible drift between the two keyframes: a loop may
  /// move the query at most this far from the map's estimate [m].
  double search_radius_m = 0;
  double distance = 1;        ///< Scan Context distance, 0 (same) to 1; 1 for a position candidate
  double fitness = 0;         ///< share of the query's points matched by the registration
  double rms_m = 0;           ///< the registration's point-to-plane RMS [m]
  double yaw_deg = 0;         ///< query's heading minus the match's, from the descriptor
  double offset_m = 0;        ///< the keyframes' separation from their walls' top views [m]
  double wall_overlap = 0;    ///< share of the query's wall cells on the match's walls there
  double wall_runner_up = 0;  ///< the best share 2 m or more from there (a ridge: near overlap)
  double correction_m = 0;    ///< how far the registration moved the query from the map's estimate
  bool accepted = false;
  std::string reason;  ///< why it was refused; empty when accepted
};

/// One sample of the altitude the floors were found from.
struct MapAltitude {
  double stamp = 0;        ///< [s]
  double pressure_pa = 0;  ///< NaN: the altitude is the LiDAR's z, not the barometer's
  double altitude_m = 0;   ///< above the start position (Eq. 1)
  int floor = 0;           ///< the floor tracker's label
};

struct MapFloor {
  int index = 0;
  double altitude_m = 0;  ///< relative to the start floor
  double ground_z_m = 0;  ///< ground level in the map frame [m]
  std::size_t keyframes = 0;
  double tilt_deg = 0;  ///< of the floor's ground plane against the map's z
};

struct MapFolder {
  std::vector<MapPoint> map;
  std::vector<MapPoint> ground;
  std::vector<StampedPose> trajectory;
  std::vector<StampedPose> keyframes;  ///< empty: keyframes.tum is not written
  std::vector<MapTransition> transitions;
  std::vector<MapElevator> elevators;
  std::vector<MapStairs> stairs;
  std::vector<MapFloor> floors;
  std::vector<MapAltitude> altitude;          ///< empty: altitude.csv is not written
  std::optional<std::vector<MapLoop>> loops;  ///< none: loops.json is not written
  std::string summary_json;                   ///< empty: summary.json is not written
};

/// Records as transitions.json, elevators.json, stairs.json and floors.json hold them.
nlohmann::json transition_json(const MapTransition& t);
nlohmann::json elevator_json(const MapElevator& e);
nlohmann::json stairs_json(const MapStairs& s);
nlohmann::json floor_json(const MapFloor& f);

/// Writes every file atomically; creates the folder.
void write_map_folder(const std::string& dir, const MapFolder& map);
/// Reads a map folder; InputError names the missing or malformed file.
MapFolder read_map_folder(const std::string& dir);

}  // namespace munes::io
