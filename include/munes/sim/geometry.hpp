#pragma once
// Solid geometry of a building spec: axis-aligned boxes for the ray caster,
// plus the derived layout of stairwells and elevators that motion planning,
// ground truth and the navigation map need.
#include <Eigen/Core>
#include <vector>

#include "munes/sim/building.hpp"

namespace munes::sim {

enum class SolidKind {
  Slab,
  Wall,
  StairStep,
  StairLanding,
  StairWall,
  ShaftWall,
  Clutter,
  Car,
  Door
};

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  SolidKind kind = SolidKind::Wall;
  float reflectivity = 0.5f;  ///< for the intensity model
  bool contains(const Eigen::Vector3d& p, double margin = 0) const {
    return (p.array() >= lo.array() - margin).all() && (p.array() <= hi.array() + margin).all();
  }
};

/// Ray against box (slab method). Returns the entry distance in [t_min, t_max]
/// or a negative value on a miss; `normal` gets the hit face normal.
double intersect_ray_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir_inv,
                         const Box& box, double t_min, double t_max, Eigen::Vector3d* normal);

/// The layout of one stairwell in world coordinates. Local frame: s along the
/// flights' up direction from the floor-landing end, w across the width.
struct StairwellLayout {
  const StairwellSpec* spec = nullptr;
  Eigen::Vector2d origin, u, v;  ///< world = origin + s u + w v
  double length = 0, width = 0;  ///< interior, along u and v
  double flight_width = 0, gap = 0.1;
  int risers_per_flight = 0;
  double rise = 0, tread = 0, run = 0;  ///< run = horizontal length of one flight
  double floor_landing = 0;
  std::vector<int> floors;  ///< floors connected, ascending

  Eigen::Vector2d world(double s, double w) const { return origin + s * u + w * v; }
  /// Point in front of the door outside the stairwell on any floor [xy].
  Eigen::Vector2d outside_door(double distance = 1.0) const;
  /// Feet path (x, y, z of the walking surface) from the inside of the door
  /// on `from_floor` to the inside of the door on `to_floor` (adjacent).
  std::vector<Eigen::Vector3d> walking_path(int from_floor, int to_floor,
                                            double floor_height) const;
};

struct ElevatorLayout {
  const ElevatorSpec* spec = nullptr;
  Rect car;                     ///< car interior
  Rect shaft;                   ///< shaft interior
  Eigen::Vector2d door_normal;  ///< unit, pointing out of the car through the doors
  double car_height = 2.4;
  std::vector<int> floors;  ///< served, ascending
  Eigen::Vector2d outside_door(double distance = 1.2) const;
  /// The car's walls, floor, ceiling and door (opening fraction 0..1) with
  /// its floor surface at car_z.
  void car_boxes(double car_z, double door_open, std::vector<Box>& out) const;
  /// Landing door of a floor (opening fraction 0..1).
  Box landing_door(double floor_z, double door_open) const;
  /// Bounds of everything that moves (car and landing doors) [for culling].
  Box moving_bounds(double lowest_z, double highest_z) const;
};

struct BuildingGeometry {
  std::vector<Box> solids;  ///< everything static
  std::vector<StairwellLayout> stairwells;
  std::vector<ElevatorLayout> elevators;
};

/// Stairwells that link floors a and b (adjacent floors only).
std::vector<std::size_t> stairwells_linking(const BuildingGeometry& geometry, int a, int b);
/// Elevators that serve both floors a and b.
std::vector<std::size_t> elevators_linking(const BuildingGeometry& geometry, int a, int b);

/// Builds the static solids and layouts. The spec must outlive the result.
BuildingGeometry build_geometry(const BuildingSpec& spec);

}  // namespace munes::sim
