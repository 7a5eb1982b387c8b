#pragma once
// The cost of moving, in seconds (paper Sec. III-C, Eqs. 4-6), with every
// parameter in one struct. Defaults are the paper's (V_rbt = V_elv = 1 m/s);
// door time and acceleration are off so its experiments reproduce.

namespace munes::planning {

struct PlannerConfig {
  double robot_speed = 1.0;     // V_rbt [m/s], paper Sec. IV-A
  double elevator_speed = 1.0;  // V_elv [m/s], paper Sec. IV-A
  /// Speed along the stair slope [m/s]; <= 0 means "same as robot_speed".
  double stairs_speed = 0.0;
  bool allow_stairs = true;  // false for a wheeled robot
  /// Time of one door event [s], charged at boarding and at exit (OpenRMF
  /// uses about 4 s); 0 = off, as in the paper.
  double elevator_door_time = 0.0;
  /// Car acceleration [m/s^2] for a trapezoidal speed profile; 0 = constant speed (paper).
  double elevator_acceleration = 0.0;
  /// The robot calls the car when it starts walking, so the wait is
  /// max(0, car arrival - robot arrival) instead of the full car travel time.
  bool call_ahead = false;

  double effective_stairs_speed() const { return stairs_speed > 0 ? stairs_speed : robot_speed; }
  /// Throws munes::InputError on a non-positive speed or a negative time.
  void validate() const;
};

/// Time the car needs to travel a vertical distance [m] (Eq. 5 with the
/// optional trapezoidal profile), doors excluded.
double elevator_travel_time(const PlannerConfig& config, double distance_m);

}  // namespace munes::planning
