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

/// stairs, elevator, same-floor, tour.
std::vector<std::string> scenario_names();

/// Plans and times a scenario. `duration` > 0 stretches it (more walking on
/// the last floor) or cuts it to that length. Throws InputError for an
/// unknown scenario or one the building cannot host (no stairs, ...).
Motion plan_scenario(const BuildingSpec& spec, const BuildingGeometry& geometry,
                     const std::string& scenario, std::uint64_t seed, double duration = 0,
                     const MotionConfig& config = {});

}  // namespace munes::sim
