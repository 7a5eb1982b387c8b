#pragma once
// Accuracy of an estimated trajectory against ground truth: absolute
// trajectory error (ATE) after a rigid Umeyama alignment, and the KITTI
// odometry benchmark's relative pose error (RPE) over path-length segments.
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "munes/core/trajectory.hpp"

namespace munes::eval {

/// Ground truth interpolated at one estimate stamp.
struct PosePair {
  double stamp = 0;
  Eigen::Isometry3d ground_truth = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
};

struct AssociationOptions {
  /// Longest ground-truth interval to interpolate across [s]; an estimate
  /// stamp inside a longer gap is skipped, since the motion there is unseen.
  double max_gap_s = 0.5;
};

/// One pair per estimate pose whose stamp lies within the ground truth's time
/// span (and not in a gap), in stamp order. Empty when nothing overlaps.
std::vector<PosePair> associate(const Trajectory& ground_truth, const Trajectory& estimate,
                                const AssociationOptions& options = {});

/// A similarity y = scale * rotation * x + translation.
struct Alignment {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1;
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const {
    return scale * rotation * x + translation;
  }
};

/// Least-squares transform taking `from` onto `to` (Umeyama 1991, closed
/// form through the SVD of the cross-covariance). Scale stays 1 unless
/// `with_scale`. Needs equally long, non-empty inputs.
Alignment umeyama_alignment(const std::vector<Eigen::Vector3d>& from,
                            const std::vector<Eigen::Vector3d>& to, bool with_scale = false);

struct AteResult {
  std::size_t pairs = 0;
  double rmse_m = 0, mean_m = 0, median_m = 0, max_m = 0;
  Alignment alignment;  ///< estimate -> ground truth
};

/// Position error of each pair after aligning all estimate positions onto
/// the ground truth ones (SE(3), or Sim(3) with `with_scale`).
AteResult absolute_trajectory_error(const std::vector<PosePair>& pairs, bool with_scale = false);

struct RpeOptions {
  /// Segment lengths along the ground-truth path [m]; KITTI uses 100..800 m
  /// for cars, 10 m suits a building.
  std::vector<double> segment_lengths_m{10.0};
  std::size_t start_step = 1;  ///< a segment starts at every start_step-th pair
};

struct RpeResult {
  std::size_t segments = 0;
  double translation_percent = 0;  ///< mean translation error / segment length x 100
  double rotation_deg_per_m = 0;   ///< mean rotation error / segment length
  double path_length_m = 0;        ///< ground-truth path over the pairs
};

/// KITTI devkit convention: a segment from pair i ends at the first pair
/// whose ground-truth path distance exceeds that of i by the length L; the
/// error is E = (est_i^-1 est_j)^-1 (gt_i^-1 gt_j), and |t(E)| / L and
/// angle(E) / L are averaged over all segments. No segment fits a path
/// shorter than L: then segments = 0 and both errors are NaN.
RpeResult relative_pose_error(const std::vector<PosePair>& pairs, const RpeOptions& options = {});

struct TrajectoryMetricsOptions {
  AssociationOptions association;
  RpeOptions rpe;
  bool align_scale = false;
};

struct TrajectoryMetrics {
  std::size_t ground_truth_poses = 0, estimate_poses = 0;
  AteResult ate;
  RpeResult rpe;
};

/// associate, then ATE and RPE. Throws InputError when either trajectory is
/// empty or no estimate stamp can be matched to the ground truth.
TrajectoryMetrics evaluate_trajectory(const Trajectory& ground_truth, const Trajectory& estimate,
                                      const TrajectoryMetricsOptions& options = {});

}  // namespace munes::eval
