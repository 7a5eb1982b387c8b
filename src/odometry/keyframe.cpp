#include "munes/odometry/keyframe.hpp"

#include <cmath>

namespace munes::odometry {

bool needs_keyframe(const Eigen::Isometry3d& last_keyframe, const Eigen::Isometry3d& pose,
                    const KeyframeConfig& config) {
  const Eigen::Isometry3d delta = last_keyframe.inverse() * pose;
  const double angle = Eigen::AngleAxisd(delta.linear()).angle();
  return delta.translation().norm() >= config.distance || angle >= config.angle_deg * M_PI / 180.0;
}

}  // namespace munes::odometry
