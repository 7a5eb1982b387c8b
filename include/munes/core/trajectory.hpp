#pragma once
// Time-indexed pose sequences and interpolation between their samples.
#include <vector>

#include "munes/core/types.hpp"

namespace munes {

/// Linear position and spherical rotation interpolation between a and b.
StampedPose interpolate(const StampedPose& a, const StampedPose& b, double stamp);

/// Poses sorted by stamp; pose_at() clamps outside the covered interval.
class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<StampedPose> poses);

  const std::vector<StampedPose>& poses() const { return poses_; }
  bool empty() const { return poses_.empty(); }
  double start_time() const;
  double end_time() const;
  StampedPose pose_at(double stamp) const;

 private:
  std::vector<StampedPose> poses_;
};

}  // namespace munes
