#include "munes/core/trajectory.hpp"

#include <algorithm>
#include <stdexcept>

namespace munes {

StampedPose interpolate(const StampedPose& a, const StampedPose& b, double stamp) {
  const double span = b.stamp - a.stamp;
  const double s = span > 0 ? std::clamp((stamp - a.stamp) / span, 0.0, 1.0) : 0.0;
  StampedPose out;
  out.stamp = stamp;
  out.position = (1 - s) * a.position + s * b.position;
  out.orientation = a.orientation.slerp(s, b.orientation).normalized();
  return out;
}

Trajectory::Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {
  std::stable_sort(poses_.begin(), poses_.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; });
}

double Trajectory::start_time() const { return poses_.empty() ? 0.0 : poses_.front().stamp; }
double Trajectory::end_time() const { return poses_.empty() ? 0.0 : poses_.back().stamp; }

StampedPose Trajectory::pose_at(double stamp) const {
  if (poses_.empty()) throw std::logic_error("Trajectory::pose_at on an empty trajectory");
  if (stamp <= poses_.front().stamp) return poses_.front();
  if (stamp >= poses_.back().stamp) return poses_.back();
  auto hi = std::upper_bound(poses_.begin(), poses_.end(), stamp,
                             [](double t, const StampedPose& p) { return t < p.stamp; });
  auto lo = hi - 1;
  return interpolate(*lo, *hi, stamp);
}

}  // namespace munes
