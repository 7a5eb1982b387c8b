#pragma once
// Correspondence threshold that adapts to how wrong the motion prediction
// usually is (the idea of KISS-ICP, Vizzo et al. 2023): the deviation
// between predicted and registered pose, expressed as the largest point
// displacement within `max_range`, is averaged over the run.
#include <Eigen/Geometry>

namespace munes::odometry {

struct AdaptiveThresholdConfig {
  double initial_sigma = 0.5;   ///< [m] until the first deviations are known
  double min_sigma = 0.05;      ///< [m] never tighter: range noise is 3 cm
  double min_deviation = 0.01;  ///< [m] smaller deviations (standing still) are not counted
};

class AdaptiveThreshold {
 public:
  explicit AdaptiveThreshold(const AdaptiveThresholdConfig& config) : config_(config) {}

  /// predicted^-1 * registered of the last scan; `lever_arm` is the RMS
  /// range of its points [m]: a rotation error moves them by about that
  /// times the angle. (KISS-ICP uses the maximum range, which indoors,
  /// with points at a few metres, inflates sigma tenfold when the robot
  /// pitches on stairs, and a loose kernel then locks onto the wrong step.)
  void add_deviation(const Eigen::Isometry3d& deviation, double lever_arm);
  /// Expected prediction error [m]: correspondences up to 3 sigma count.
  double sigma() const;

 private:
  AdaptiveThresholdConfig config_;
  double sum_squares_ = 0;
  std::size_t samples_ = 0;
};

}  // namespace munes::odometry
