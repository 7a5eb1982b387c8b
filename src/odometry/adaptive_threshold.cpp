#include "munes/odometry/adaptive_threshold.hpp"

#include <algorithm>
#include <cmath>

namespace munes::odometry {

void AdaptiveThreshold::add_deviation(const Eigen::Isometry3d& deviation, double lever_arm) {
  const double angle = Eigen::AngleAxisd(deviation.linear()).angle();
  // A rotation by `angle` moves a point at range r by the chord 2 r sin(a/2).
  const double displacement =
      2.0 * lever_arm * std::sin(angle / 2.0) + deviation.translation().norm();
  if (displacement < config_.min_deviation) return;
  sum_squares_ += displacement * displacement;
  ++samples_;
}

double AdaptiveThreshold::sigma() const {
  if (samples_ == 0) return config_.initial_sigma;
  return std::max(config_.min_sigma, std::sqrt(sum_squares_ / samples_));
}

}  // namespace munes::odometry
