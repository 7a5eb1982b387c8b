#pragma once
// Keyframes: the scans the mapping back end keeps, one every `distance` or
// `angle` of motion (the paper's reference front end: 0.25 m, 5 deg).
#include <Eigen/Geometry>
#include <cstddef>

#include "munes/core/types.hpp"
#include "munes/odometry/degeneracy.hpp"

namespace munes::odometry {

struct KeyframeConfig {
  double distance = 0.25;  ///< a new keyframe after moving this far [m]
  double angle_deg = 5.0;  ///< ... or turning this much [deg]
};

/// How well a scan was registered.
struct RegistrationQuality {
  std::size_t correspondences = 0;
  std::size_t source_points = 0;
  double rms_residual = 0;  ///< [m]
  int iterations = 0;
  bool converged = false;
  bool failed = false;  ///< the pose is the motion prediction only
  Degeneracy degeneracy;
  double inlier_ratio() const {
    return source_points ? double(correspondences) / double(source_points) : 0.0;
  }
};

struct Keyframe {
  std::size_t index = 0;  ///< scan number in the run (0-based, accepted scans)
  double stamp = 0;       ///< scan header stamp [s]
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< sensor in the odometry frame
  /// Deskewed, range-cropped points in the sensor frame at `stamp` (scan.stamp
  /// is `stamp` too), with
  /// intensity, ring and time kept.
  Scan scan;
  RegistrationQuality quality;
};

/// True when `pose` is far enough from the last keyframe's.
bool needs_keyframe(const Eigen::Isometry3d& last_keyframe, const Eigen::Isometry3d& pose,
                    const KeyframeConfig& config);

}  // namespace munes::odometry
