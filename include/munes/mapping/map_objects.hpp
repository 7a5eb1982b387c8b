#pragma once
// Elevators and stairs as objects of the map: each ride's car from the walls
// the enclosed scans saw, rides in one shaft joined into one elevator, and
// the flights' footprints from the walked path.
#include <map>
#include <vector>

#include "munes/baro/transition.hpp"
#include "munes/io/map_folder.hpp"
#include "munes/mapping/keyframe_store.hpp"

namespace munes::mapping {

/// One ride as the map saw it: the car's footprint in the map frame.
struct RideObservation {
  io::MapRide ride;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< car centre [m]
  double yaw = 0, width_m = 0, depth_m = 0;          ///< 0 size: walls not seen
  /// Unit directions (map frame) from the centre to where the robot crossed
  /// out of the footprint, the last time before the ride and the first after.
  std::vector<Eigen::Vector2d> doors;
};

/// The ride's car: the median footprint of its enclosed scans (`poses` are
/// the scans' corrected poses), or where the robot stood when no scan saw
/// the walls all round.
RideObservation observe_ride(const baro::Transition& ride, const std::vector<ScanRecord>& scans,
                             const std::vector<Eigen::Isometry3d>& poses);

/// Rides whose car centres lie within `same_shaft_m` are one elevator; its
/// floors are those its rides joined, with their ground z from `ground_z`.
std::vector<io::MapElevator> group_elevators(const std::vector<RideObservation>& rides,
                                             const std::map<int, double>& ground_z,
                                             double same_shaft_m);

/// The paper's hollow cuboid at a shaft: points on the car's walls every
/// `spacing_m`, from the lowest floor's ground to `height_m` above the
/// highest, the door sides (faces the rides' `doors` went through) left open.
std::vector<io::MapPoint> shaft_column(const io::MapElevator& elevator,
                                       const std::vector<Eigen::Vector2d>& doors,
                                       const std::map<int, double>& ground_z, double spacing_m,
                                       double height_m);

/// A stairs transition's flights: the box of the sensor positions walked
/// between its ends.
io::MapStairs stairs_object(const baro::Transition& transition, const std::vector<double>& stamps,
                            const std::vector<Eigen::Isometry3d>& poses, int number);

}  // namespace munes::mapping
