#pragma once
// Robot motion through a building: walking with acceleration limits and
// smooth turns, stairs with the pitch and bounce of real steps, elevator
// rides with waiting, doors and trapezoidal car motion, pauses.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "munes/core/trajectory.hpp"
#include "munes/sim/floor_grid.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/raycast.hpp"

namespace munes::sim {

struct MotionConfig {
  double walk_speed = 1.0;          ///< [m/s]
  double walk_accel = 0.5;          ///< [m/s^2]
  double lateral_accel = 0.5;       ///< limits speed in turns [m/s^2]
  double corner_radius = 0.6;       ///< of rounded turns [m]
  double turn_rate = 1.0;           ///< in-place turns [rad/s]
  double stairs_speed = 0.35;       ///< horizontal speed on stairs [m/s]
  double car_walk_speed = 0.5;      ///< into and out of an elevator car [m/s]
  double robot_radius = 0.35;       ///< clearance from walls [m]
  double step_bounce = 0.02;        ///< vertical bounce per step [m]
  double stair_pitch_factor = 0.5;  ///< share of the stair slope the body pitches
  double step_pitch_deg = 1.5;      ///< pitch oscillation per step
};

/// One interval of the run, as written to segments.json.
struct MotionSegment {
  std::string kind;                  ///< floor | stairs | elevator
  int floor = 0;                     ///< for floor
  int from_floor = 0, to_floor = 0;  ///< for stairs and elevator
  std::string via;                   ///< stairwell or elevator name
  double t_start = 0, t_end = 0;
};

/// Where an elevator car is and how open its doors are, over time.
class ElevatorTimeline {
 public:
  ElevatorTimeline(double initial_z, double speed, double accel)
      : speed_(speed), accel_(accel), idle_z_(initial_z) {}
  /// Car moves from where it is at t0 (it must be idle) to z; returns arrival time.
  double move(double t0, double z);
  /// Doors open (or close) linearly over [t0, t0 + duration].
  void doors(double t0, double duration, bool open);
  double car_z(double t) const;
  double door_open(double t) const;
  double z_at_end() const { return idle_z_; }
  /// Duration of a trapezoidal move over distance d.
  double travel_time(double d) const;

 private:
  struct Move {
    double t0, t1, z0, z1;
  };
  struct Door {
    double t0, t1;
    bool open;
  };
  double speed_, accel_;
  double idle_z_;
  std::vector<Move> moves_;
  std::vector<Door> doors_;
};

/// Builds a run step by step; time only moves forward.
class MotionBuilder {
 public:
  MotionBuilder(const BuildingSpec& spec, const BuildingGeometry& geometry, MotionConfig config,
                int start_floor, const Eigen::Vector2d& start_xy, double start_yaw);

  int floor() const { return floor_; }
  double time() const { return t_; }
  Eigen::Vector2d position() const { return xy_; }
  const FloorGrid& grid(int floor);

  /// Walks to a point on the current floor; false when it cannot be reached.
  bool walk_to(const Eigen::Vector2d& goal);
  void pause(double seconds);
  void turn_to(double yaw);
  /// Walks to the stairwell door, up or down to the adjacent floor, and out.
  bool take_stairs(size_t stairwell, int to_floor);
  /// Walks to the elevator, calls it, rides to `to_floor`, walks out.
  bool ride_elevator(size_t elevator, int to_floor);

  /// Base poses (dense keypoints), segments, elevator timelines, door times.
  Trajectory base_trajectory() const { return Trajectory(poses_); }
  const std::vector<MotionSegment>& segments() const { return segments_; }
  const std::vector<ElevatorTimeline>& elevators() const { return elevators_; }
  const std::vector<double>& door_events() const { return door_events_; }
  /// Closes the open floor segment at the current time.
  void finish();

 private:
  void emit(double t, const Eigen::Vector3d& p, double yaw, double pitch = 0, double roll = 0);
  /// Follows a 3D polyline with rounded corners and a speed profile.
  void follow(const std::vector<Eigen::Vector3d>& path, double speed, bool stairs,
              bool keep_heading = false);
  void begin_segment(const MotionSegment& s);

  const BuildingSpec& spec_;
  const BuildingGeometry& geo_;
  MotionConfig cfg_;
  std::map<int, std::unique_ptr<FloorGrid>> grids_;
  int floor_;
  Eigen::Vector2d xy_;
  double z_;
  double yaw_;
  double t_ = 0;
  std::vector<StampedPose> poses_;
  std::vector<MotionSegment> segments_;
  std::vector<ElevatorTimeline> elevators_;
  std::vector<double> door_events_;
};

/// The moving boxes of all elevators at time t.
void elevator_boxes_at(const BuildingSpec& spec, const BuildingGeometry& geometry,
                       const std::vector<ElevatorTimeline>& timelines, double t, DynamicBoxes& out);

}  // namespace munes::sim
