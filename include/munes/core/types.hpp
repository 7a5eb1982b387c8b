#pragma once
// Plain data types shared by every module. This header is also compiled by
// the C++17 ROS bag adapter, so it must stay C++17-clean.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace munes {

/// One LiDAR return as the Velodyne ROS driver publishes it.
struct PointXYZIRT {
  float x = 0, y = 0, z = 0;
  float intensity = 0;
  std::uint16_t ring = 0;  ///< laser ring, 0 = lowest beam
  float time = 0;          ///< seconds since the scan's first firing
};

/// One sweep of the sensor, points in the sensor frame at their firing time.
struct Scan {
  double stamp = 0;  ///< header stamp: time of the first firing [s]
  std::string frame_id = "velodyne";
  std::vector<PointXYZIRT> points;
  bool has_ring = true;  ///< false when the source had no ring field
  bool has_time = true;  ///< false when the source had no per-point time
};

/// One barometer reading.
struct PressureSample {
  double stamp = 0;        ///< [s]
  double pressure_pa = 0;  ///< [Pa]
  double variance = 0;     ///< [Pa^2], 0 when unknown
};

/// A pose with a time stamp (TUM trajectory line).
struct StampedPose {
  double stamp = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  static StampedPose from_isometry(double stamp, const Eigen::Isometry3d& T) {
    StampedPose p;
    p.stamp = stamp;
    p.position = T.translation();
    p.orientation = Eigen::Quaterniond(T.linear()).normalized();
    return p;
  }

  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = orientation.normalized().toRotationMatrix();
    T.translation() = position;
    return T;
  }
};

}  // namespace munes
