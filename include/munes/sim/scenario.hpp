#pragma once
// Scenarios: routes through a building drawn from a seed.
#include <cstdint>
#include <string>
#include <vector>

#include "munes/sim/motion.hpp"

namespace munes::sim {

/// A finished run of the robot base: dense poses, segments, elevator states.
struct Motion {
  Trajectory base;
  std::vector<MotionSegment> segments;
  std::vector<ElevatorTimeline> elevators;
  std::vector<double> door_events;
  double duration = 0;
};

/// The run a builder has made so far (it should be finished).
Motion to_motion(const MotionBuilder& builder);

/// stairs, elevator, same-floor, tour.
std::vector<std::string> scenario_names();

/// Plans and times a scenario. `duration` > 0 stretches it (more walking on
/// the last floor) or cuts it to that length. Throws InputError for an
/// unknown scenario or one the building cannot host (no stairs, ...).
Motion plan_scenario(const BuildingSpec& spec, const BuildingGeometry& geometry,
                     const std::string& scenario, std::uint64_t seed, double duration = 0,
                     const MotionConfig& config = {});

/// A route given step by step (`munes simulate --route FILE`):
///
///   start: {floor: 1, x: 5.0, y: 8.0, yaw_deg: 0}
///   steps:
///     - walk: [20.0, 8.0]          # on the current floor, around obstacles
///     - pause: 5                   # seconds
///     - stairs: {to: 2}            # via the first stairwell linking the floors,
///     - stairs: {to: 1, via: S1}   #   or the one named
///     - elevator: {to: 1, via: E0}
struct RouteStep {
  enum class Kind { Walk, Pause, Stairs, Elevator } kind = Kind::Walk;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double seconds = 0;
  int to_floor = 0;
  std::string via;  ///< stairwell or elevator name; empty = any that links the floors
};

struct RouteSpec {
  int start_floor = 0;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double start_yaw = 0;  ///< [rad]
  std::vector<RouteStep> steps;
};

/// Parses a route; InputError names the offending step or field.
RouteSpec parse_route_yaml(const std::string& text, const std::string& source = "route");
RouteSpec load_route(const std::string& path);

/// Times a route. InputError when a step cannot be done (a goal in a wall,
/// no stairs between the floors, ...), naming the step.
Motion plan_route(const BuildingSpec& spec, const BuildingGeometry& geometry,
                  const RouteSpec& route, const MotionConfig& config = {});

}  // namespace munes::sim
