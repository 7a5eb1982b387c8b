#pragma once
// What the robot does on a leg, segment by segment, with times that add up.
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "munes/planning/route_search.hpp"

namespace munes::planning {

struct Segment {
  MoveMode mode = MoveMode::kWalk;
  double t_start_s = 0;  // since the leg start
  double t_end_s = 0;
  double length_m = 0;                  // walked, climbed along the slope, or ridden vertically
  std::vector<Eigen::Vector3d> points;  // polyline in the map frame [m]
  int floor_start = 0;
  int floor_end = 0;
  // Elevator segments only: t_end_s - t_start_s = wait_s + door_s + ride_s.
  std::string elevator;
  int call_floor = -1;  // where the car was when the robot called it
  int board_floor = -1;
  int exit_floor = -1;
  double wait_s = 0;
  double door_s = 0;
  double ride_s = 0;
};

struct Leg {
  std::string from;  // "F:x,y"
  std::string to;
  double time_s = 0;
  std::vector<Segment> segments;
  CarFloors cars_before;
  CarFloors cars_after;  // each ridden car is left where the robot got out
};

/// Turns a searched path into segments (walk, stairs, elevator) with times.
Leg make_leg(const NavGraph& graph, const RoutePath& path, const CarFloors& cars_before,
             std::string from, std::string to);

/// The car floors after following path from cars_before.
CarFloors cars_after(const NavGraph& graph, const RoutePath& path, CarFloors cars_before);

/// The CLI's JSON (segment times counted from the start of the first leg): {"format":
/// "munes.itinerary/1", "frame": "map", "total_time_s", "legs":
/// [{"from", "to", "time_s", "segments": [...]}], "order"}.
nlohmann::json itinerary_json(const std::vector<Leg>& legs, const std::vector<int>& order);

}  // namespace munes::planning
