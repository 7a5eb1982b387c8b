#pragma once
// --mount x,y,z,roll,pitch,yaw (m, deg): the sensor's pose on the robot base.
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "munes/core/error.hpp"

namespace munes::cli {

inline Eigen::Isometry3d mount_from_option(const std::vector<double>& m) {
  if (m.size() != 6) throw InputError("--mount needs six numbers: x y z roll pitch yaw");
  const double d2r = M_PI / 180;
  return Eigen::Translation3d(m[0], m[1], m[2]) *
         Eigen::AngleAxisd(m[5] * d2r, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(m[4] * d2r, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(m[3] * d2r, Eigen::Vector3d::UnitX());
}

}  // namespace munes::cli
