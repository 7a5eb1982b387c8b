#include "munes/odometry/vertical_motion.hpp"

#include <algorithm>
#include <cmath>

namespace munes::odometry {

double predicted_vertical_step(const Eigen::Vector3d& world_step, double dt,
                               const VerticalMotionState& state,
                               const VerticalMotionConfig& config) {
  double z = world_step.z();
  if (config.hold_when_level && state.tilt_deg <= config.level_max_tilt_deg) {
    z = 0;
  } else {
    if (state.unconstrained) z = state.mean_speed * dt;
    // The pitch says which way. With z free the mean rate says how fast
    // where it agrees and is faster (it lags less at the top of a climb,
    // where the pitch eases first); where the scan measures z the velocity
    // stands unless it goes against the pitch (a registration slip carried
    // on predicted a descent nose up, 0.37 m in a second).
    if (config.use_pitch_rise) {
      const bool against = z * state.pitch_rise < 0;
      const bool agrees_faster =
          z * state.pitch_rise > 0 && std::abs(z) > std::abs(state.pitch_rise);
      if (state.unconstrained ? !agrees_faster : against) z = state.pitch_rise;
    }
  }
  const double max_rise = config.max_speed * dt;
  z = std::clamp(z, -max_rise, max_rise);
  if (config.max_climb_slope > 0) {
    const double max_climb = config.max_climb_slope * world_step.head<2>().norm();
    z = std::clamp(z, -max_climb, max_climb);
  }
  return z;
}

double pitched_run(double slope, double run, double full_climb_pitch_deg) {
  const double full = std::tan(full_climb_pitch_deg * M_PI / 180.0);
  const double share = full > 0 ? std::min(1.0, std::abs(slope) / full) : 1.0;
  return std::copysign(share * run, slope);
}

double ground_slope_along(const Eigen::Vector3d& up, const Eigen::Vector2d& direction) {
  if (!(up.z() > 1e-6)) return 0;
  return -(up.x() * direction.x() + up.y() * direction.y()) / up.z();
}

Eigen::Vector3d robot_up(const Eigen::Matrix3d& sensor, const Eigen::Matrix3d& mount) {
  return (sensor * mount.transpose()).col(2);
}

Eigen::Vector3d mast_step(const Eigen::Matrix3d& before, const Eigen::Matrix3d& after,
                          const Eigen::Matrix3d& mount, double pivot_height) {
  return pivot_height * (robot_up(after, mount) - robot_up(before, mount));
}

double robot_tilt_deg(const Eigen::Matrix3d& sensor, const Eigen::Matrix3d& mount) {
  return std::acos(std::clamp(robot_up(sensor, mount).z(), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace munes::odometry
