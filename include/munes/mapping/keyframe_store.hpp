#pragma once
// What the mapper keeps of a run while it is read: a compact record per scan
// (its odometry pose and how well it was registered) and per keyframe (its
// cloud, downsampled so that an hour of recording fits in memory).
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::mapping {

/// A keyframe point in the sensor frame at the keyframe's stamp.
struct LocalPoint {
  float x = 0, y = 0, z = 0, intensity = 0;
  std::uint16_t ring = 0;
};

/// The car's walls as one enclosed scan saw them, in the sensor's horizontal
/// frame: a rectangle (centre, yaw of its width axis, width, depth).
struct CarFootprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double yaw = 0;  ///< [rad]
  double width_m = 0, depth_m = 0;
};

struct ScanRecord {
  double stamp = 0;                                            ///< header stamp [s]
  Eigen::Isometry3d odometry = Eigen::Isometry3d::Identity();  ///< sensor, odometry frame
  /// Normalised translation information of the registration, world frame
  /// (odometry::OdometryStep::translation_information).
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  bool enclosed = false;  ///< inside a closed car: the odometry held the pose
  bool failed = false;    ///< the pose is the motion prediction only
  bool has_footprint = false;
  CarFootprint footprint;  ///< when enclosed and the walls were seen all round
};

struct KeyframeRecord {
  double stamp = 0;  ///< mid-sweep stamp of the points [s]
  Eigen::Isometry3d odometry = Eigen::Isometry3d::Identity();
  std::size_t scan = 0;  ///< index of its scan in the records
  std::vector<LocalPoint> points;
  /// The walls' direction modulo 90 deg in the odometry's local map there
  /// (wall_direction.hpp) [rad]; NaN where no dominant direction was seen.
  double wall_angle = std::numeric_limits<double>::quiet_NaN();
  /// Height of the sensor above the floor under it (floor_below) [m]; NaN: not seen.
  double height_above_floor = std::numeric_limits<double>::quiet_NaN();
};

/// How far the floor lies below the sensor: the densest 2 cm level of the
/// ground rings' returns (0..max_ground_ring) within `radius_m`, levelled by
/// `attitude` [m]; NaN with fewer than 50 such returns. A VLP-16's lowest ring
/// (-15 deg) meets the floor 3.7 times the sensor's height away: 8 m covers
/// sensors up to 2 m high.
double floor_below(const Scan& scan, const Eigen::Matrix3d& attitude, int max_ground_ring,
                   double radius_m = 8.0);

/// One point per `voxel_m` cube (the first), in the scan's order.
std::vector<LocalPoint> downsample(const Scan& scan, double voxel_m);

/// The smallest rectangle holding the 2nd to 98th percentiles of the
/// horizontal returns within `max_range_m` and 1 m of the sensor's height
/// (a closed car's walls), over yaws in 1 deg steps; none with too few returns.
bool car_footprint(const Scan& scan, double max_range_m, CarFootprint* out);

}  // namespace munes::mapping
