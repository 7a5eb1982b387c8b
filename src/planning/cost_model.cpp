#include "munes/planning/cost_model.hpp"

#include <cmath>
#include <string>

#include "munes/core/error.hpp"

namespace munes::planning {

void PlannerConfig::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v))
      throw InputError(std::string(name) + " must be a positive speed, got " + std::to_string(v));
  };
  positive(robot_speed, "robot speed");
  positive(elevator_speed, "elevator speed");
  if (stairs_speed < 0 || !std::isfinite(stairs_speed))
    throw InputError("stairs speed must be positive (or 0 for the robot speed), got " +
                     std::to_string(stairs_speed));
  if (elevator_door_time < 0 || !std::isfinite(elevator_door_time))
    throw InputError("elevator door time must not be negative");
  if (elevator_acceleration < 0 || !std::isfinite(elevator_acceleration))
    throw InputError("elevator acceleration must not be negative");
}

double elevator_travel_time(const PlannerConfig& config, double distance_m) {
  const double d = std::abs(distance_m), v = config.elevator_speed,
               a = config.elevator_acceleration;
  if (a <= 0) return d / v;
  // Trapezoid: accelerate to v, cruise, brake; a triangle when d is too short to reach v.
  if (d >= v * v / a) return d / v + v / a;
  return 2.0 * std::sqrt(d / a);
}

}  // namespace munes::planning
