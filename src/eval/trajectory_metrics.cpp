#include "munes/eval/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "munes/core/error.hpp"

namespace munes::eval {

std::vector<PosePair> associate(const Trajectory& ground_truth, const Trajectory& estimate,
                                const AssociationOptions& options) {
  std::vector<PosePair> pairs;
  const auto& gt = ground_truth.poses();
  if (gt.empty()) return pairs;
  for (const StampedPose& est : estimate.poses()) {
    if (est.stamp < gt.front().stamp || est.stamp > gt.back().stamp) continue;
    const auto hi = std::lower_bound(gt.begin(), gt.end(), est.stamp,
                                     [](const StampedPose& p, double t) { return p.stamp < t; });
    StampedPose truth = *hi;
    if (hi->stamp != est.stamp) {
      const auto lo = hi - 1;  // exists: est.stamp > gt.front().stamp here
      if (hi->stamp - lo->stamp > options.max_gap_s) continue;
      truth = interpolate(*lo, *hi, est.stamp);
    }
    pairs.push_back({est.stamp, truth.isometry(), est.isometry()});
  }
  return pairs;
}

AteResult absolute_trajectory_error(const std::vector<PosePair>& pairs, bool with_scale) {
  AteResult out;
  out.pairs = pairs.size();
  if (pairs.empty()) return out;
  std::vector<Eigen::Vector3d> estimated, truth;
  for (const PosePair& p : pairs) {
    estimated.push_back(p.estimate.translation());
    truth.push_back(p.ground_truth.translation());
  }
  out.alignment = umeyama_alignment(estimated, truth, with_scale);
  std::vector<double> errors;
  double sum = 0, sum_squares = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double e = (truth[i] - out.alignment.apply(estimated[i])).norm();
    errors.push_back(e);
    sum += e;
    sum_squares += e * e;
  }
  const double n = static_cast<double>(errors.size());
  out.rmse_m = std::sqrt(sum_squares / n);
  out.mean_m = sum / n;
  out.max_m = *std::max_element(errors.begin(), errors.end());
  std::sort(errors.begin(), errors.end());
  const std::size_t mid = errors.size() / 2;
  out.median_m = errors.size() % 2 ? errors[mid] : 0.5 * (errors[mid - 1] + errors[mid]);
  return out;
}

namespace {

double rotation_angle(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return 2 * std::atan2(q.vec().norm(), std::abs(q.w()));  // in [0, pi], stable near 0
}

}  // namespace

RpeResult relative_pose_error(const std::vector<PosePair>& pairs, const RpeOptions& options) {
  RpeResult out;
  std::vector<double> distance(pairs.size(), 0.0);  // along the ground truth
  for (std::size_t i = 1; i < pairs.size(); ++i)
    distance[i] =
        distance[i - 1] +
        (pairs[i].ground_truth.translation() - pairs[i - 1].ground_truth.translation()).norm();
  out.path_length_m = distance.empty() ? 0.0 : distance.back();
  double translation_sum = 0, rotation_sum = 0;
  const std::size_t step = std::max<std::size_t>(options.start_step, 1);
  for (std::size_t first = 0; first < pairs.size(); first += step) {
    for (double length : options.segment_lengths_m) {
      if (!(length > 0)) continue;
      // First pair strictly beyond the length, as the KITTI devkit's
      // lastFrameFromSegmentLength.
      const auto beyond =
          std::upper_bound(distance.begin() + first, distance.end(), distance[first] + length);
      if (beyond == distance.end()) continue;
      const std::size_t last = beyond - distance.begin();
      const Eigen::Isometry3d gt_delta =
          pairs[first].ground_truth.inverse() * pairs[last].ground_truth;
      const Eigen::Isometry3d est_delta = pairs[first].estimate.inverse() * pairs[last].estimate;
      const Eigen::Isometry3d error = est_delta.inverse() * gt_delta;
      translation_sum += error.translation().norm() / length;
      rotation_sum += rotation_angle(error.linear()) / length;
      ++out.segments;
    }
  }
  if (out.segments == 0) {
    out.translation_percent = out.rotation_deg_per_m = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  out.translation_percent = 100.0 * translation_sum / out.segments;
  out.rotation_deg_per_m = rotation_sum / out.segments * 180.0 / M_PI;
  return out;
}

TrajectoryMetrics evaluate_trajectory(const Trajectory& ground_truth, const Trajectory& estimate,
                                      const TrajectoryMetricsOptions& options) {
  if (ground_truth.empty()) throw InputError("ground truth trajectory has no poses");
  if (estimate.empty()) throw InputError("estimated trajectory has no poses");
  const std::vector<PosePair> pairs = associate(ground_truth, estimate, options.association);
  if (pairs.empty()) {
    std::ostringstream why;
    why.precision(17);
    const bool overlap = estimate.end_time() >= ground_truth.start_time() &&
                         estimate.start_time() <= ground_truth.end_time();
    why << (overlap ? "no estimate stamp falls in ground truth gaps shorter than "
                    : "no time overlap: ");
    if (overlap)
      why << options.association.max_gap_s << " s";
    else
      why << "estimate spans [" << estimate.start_time() << ", " << estimate.end_time()
          << "] s, ground truth [" << ground_truth.start_time() << ", " << ground_truth.end_time()
          << "] s";
    throw InputError(why.str());
  }
  TrajectoryMetrics out;
  out.ground_truth_poses = ground_truth.poses().size();
  out.estimate_poses = estimate.poses().size();
  out.ate = absolute_trajectory_error(pairs, options.align_scale);
  out.rpe = relative_pose_error(pairs, options.rpe);
  return out;
}

}  // namespace munes::eval
