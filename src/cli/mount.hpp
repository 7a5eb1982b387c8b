#pragma once
// --mount x,y,z,roll,pitch,yaw (m, deg): the sensor's pose on the robot base.
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "munes/core/error.hpp"

namespace munes::cli {

/// Also for any pose option given the same way (`name` for the message).
inline Eigen::Isometry3d mount_from_option(const std::vector<double>& m,
                                           const char* name = "--mount") {
  if (m.size() != 6)
    throw InputError(std::string(name) + " needs six numbers: x y z roll pitch yaw");
  for (double v : m)
    if (!std::isfinite(v)) throw InputError(std::string(name) + ": every number must be finite");
  const double d2r = M_PI / 180;
  return Eigen::Translation3d(m[0], m[1], m[2]) *
         Eigen::AngleAxisd(m[5] * d2r, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(m[4] * d2r, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(m[3] * d2r, Eigen::Vector3d::UnitX());
}

}  // namespace munes::cli
