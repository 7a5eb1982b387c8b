#pragma once
// The floor under the robot, seen in one scan: a LiDAR-only gravity
// reference. Building floors are level, so the normal of the floor patch
// around the robot, seen in the sensor frame, tells the sensor's roll and
// pitch whatever the body does (it pitches on stair landings too). Without
// it, small roll and pitch errors are unobservable in the local map (the
// map tilts with them), and a tilted floor turns walking into climbing and,
// held by the altitude prior, into a false constraint along a corridor
// (in a long corridor the estimate stood still for 20 m).
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace munes::odometry {

struct GroundPlaneConfig {
  double min_distance = 1.0;     ///< horizontal distance of candidate points [m]
  double max_distance = 12.0;    ///< beyond it the floor is a few sparse rings [m]
  double min_height = 0.2;       ///< below the sensor [m]
  double max_height = 3.0;       ///< below the sensor at most [m]
  double bin = 0.05;             ///< height histogram bin [m]
  double band = 0.15;            ///< first selection around the histogram's mode [m]
  double inlier = 0.04;          ///< refit with the points this close to the plane [m]
  double max_rms = 0.015;        ///< of the inliers [m]
  std::size_t min_points = 150;  ///< inliers a plane needs
  /// Least spread (square root of the middle eigenvalue) [m]: a floor seen
  /// over several rings, not one tread or one ring's arc. Smaller patches
  /// (a landing, the floor at a flight's foot, 0.5-0.9 m) take in the
  /// flight's nosings and come out tilted by up to 0.8 deg. Of the planes
  /// fitted around stair flights, 12 % were off by more than 0.3 deg from
  /// 0.5 m, 1 % from 1 m.
  double min_spread = 1.0;
  /// Largest share of the candidates more than `below` under the plane: a
  /// floor is the lowest surface around; a slab cut through a stairwell
  /// has the lower treads under it. Beside a stairwell the flights below
  /// are seen through the well, 6-14 % of the candidates: at 5 % half the
  /// scans there found no floor, and a tilt carried out of the stairwell
  /// drifted z on the next storey (0.4 deg held on the floor after a
  /// descent).
  double max_below_share = 0.3;
  double below = 0.1;
  /// Largest tilt from the predicted vertical [rad]: the plane through the
  /// nosings of a flight (30 deg) is not a floor.
  double max_tilt = 15.0 * 3.14159265358979 / 180;
};

struct GroundPlane {
  Eigen::Vector3d normal;  ///< sensor frame, pointing up (towards the sensor)
  double height = 0;       ///< of the sensor above the plane [m]
  double rms = 0;          ///< of the inliers [m]
  double spread = 0;       ///< square root of the middle eigenvalue [m]
  std::size_t points = 0;  ///< inliers
};

/// Fits the floor under the sensor in `points` (sensor frame): the mode of
/// the points' heights below the sensor, refitted as a plane on the points
/// close to it (chosen again from all candidates each round, so the plane,
/// not the predicted tilt, decides). `attitude` is the predicted sensor
/// rotation in a gravity-aligned frame (only which way is down matters).
/// Nothing when no floor is seen (stairs, a lift car).
std::optional<GroundPlane> fit_ground_plane(const std::vector<Eigen::Vector3d>& points,
                                            const Eigen::Matrix3d& attitude,
                                            const GroundPlaneConfig& config = {});

/// The floor under a sensor whose tilt is not known (the first scans: a
/// mount pitched 10 deg puts the floor 2 m higher 12 m ahead than behind, and
/// the level search finds none): fit_ground_plane from the sensor's own
/// attitude, then from tilts up to `max_tilt_deg` either way about x and y
/// in `step_deg` steps, the fit with the most inliers.
std::optional<GroundPlane> find_ground_plane(const std::vector<Eigen::Vector3d>& points,
                                             const GroundPlaneConfig& config,
                                             double max_tilt_deg = 20, double step_deg = 5);

}  // namespace munes::odometry
