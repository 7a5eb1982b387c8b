#include "munes/odometry/lidar_odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace munes::odometry {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point& t) {
  const Clock::time_point now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

StampedPose stamped(double stamp, const Eigen::Isometry3d& T) {
  StampedPose p;
  p.stamp = stamp;
  p.position = T.translation();
  p.orientation = Eigen::Quaterniond(T.linear()).normalized();
  return p;
}

RegistrationQuality quality_of(const RegistrationResult& r) {
  RegistrationQuality q;
  q.correspondences = r.correspondences;
  q.source_points = r.source_points;
  q.rms_residual = r.rms_residual;
  q.iterations = r.iterations;
  q.converged = r.converged;
  q.failed = r.failed;
  q.degeneracy = r.degeneracy;
  return q;
}

Scan deskewed_scan(const Scan& input, const std::vector<PointXYZIRT>& points,
                   const std::vector<Eigen::Vector3d>& deskewed) {
  Scan out;
  out.stamp = input.stamp;
  out.frame_id = input.frame_id;
  out.has_ring = input.has_ring;
  out.has_time = input.has_time;
  out.points = points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    out.points[i].x = static_cast<float>(deskewed[i].x());
    out.points[i].y = static_cast<float>(deskewed[i].y());
    out.points[i].z = static_cast<float>(deskewed[i].z());
  }
  return out;
}

}  // namespace

LidarOdometry::LidarOdometry(const OdometryConfig& config,
                             std::function<void(const std::string&)> warn)
    : config_(config),
      warn_(std::move(warn)),
      map_(config.map),
      threshold_(config.threshold, config.preprocessing.max_range) {}

void LidarOdometry::warn_once(const std::string& kind, const std::string& message) {
  if (std::find(warned_.begin(), warned_.end(), kind) != warned_.end()) return;
  warned_.push_back(kind);
  if (warn_) warn_(message);
}

Eigen::Isometry3d LidarOdometry::predicted_motion(double dt) const {
  // Constant velocity: the last inter-scan motion, rescaled to this gap.
  Eigen::Isometry3d motion = last_motion_dt_ > 0 ? scale_motion(last_motion_, dt / last_motion_dt_)
                                                 : Eigen::Isometry3d::Identity();
  if (config_.hold_unconstrained_vertical && vertical_unconstrained_) {
    // Remove the world-vertical part of the predicted translation.
    Eigen::Vector3d world_step = pose_.linear() * motion.translation();
    world_step.z() = 0;
    motion.translation() = pose_.linear().transpose() * world_step;
  }
  return motion;
}

OdometryStep LidarOdometry::process(const Scan& scan) {
  OdometryStep step;
  ++summary_.scans;
  step.input_points = scan.points.size();
  auto skip = [&](const std::string& why) {
    step.skip_reason = why;
    ++summary_.skipped;
    if (warn_) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "scan at %.6f skipped: ", scan.stamp);
      warn_(buf + why);
    }
    return step;
  };
  if (!std::isfinite(scan.stamp)) return skip("its stamp is not a finite number");
  if (!trajectory_.empty() && scan.stamp <= last_stamp_)
    return skip(scan.stamp == last_stamp_ ? "same stamp as the previous scan"
                                          : "stamp goes backwards");
  if (scan.points.empty()) return skip("no points");

  Clock::time_point t = Clock::now();
  CroppedScan cropped = crop_scan(scan, config_.preprocessing);
  step.times.crop = ms_since(t);
  step.cropped_points = cropped.points.size();
  if (cropped.non_finite > 0) {
    summary_.non_finite_points += cropped.non_finite;
    warn_once("non-finite",
              "points with NaN or inf coordinates are dropped (first seen in scan at " +
                  std::to_string(scan.stamp) + ")");
  }
  if (cropped.points.size() < config_.registration.min_correspondences)
    return skip("only " + std::to_string(cropped.points.size()) + " valid points in range");
  if (!scan.has_time) warn_once("no-time", "scans have no per-point time field: deskewing is off");
  if (!scan.has_ring) warn_once("no-ring", "scans have no ring field: keyframe points get ring 0");

  const bool first = trajectory_.empty();
  const double dt = first ? 0.0 : scan.stamp - last_stamp_;
  const Eigen::Isometry3d motion = first ? Eigen::Isometry3d::Identity() : predicted_motion(dt);
  // The internal pose is the sensor's at the middle of the sweep (see
  // deskew() for why); the reported one is at the scan stamp.
  const bool deskew_points = config_.deskew && scan.has_time;
  const double reference_time = deskew_points ? sweep_duration(cropped.points) / 2 : 0.0;
  const std::vector<Eigen::Vector3d> points =
      deskew_points && !first ? deskew(cropped.points, motion, dt, reference_time)
                              : positions(cropped.points);
  step.times.deskew = ms_since(t);

  const double voxel = config_.map.voxel_size;
  const std::vector<Eigen::Vector3d> frame =
      voxel_downsample(points, voxel * config_.map_voxel_factor);
  double source_voxel = voxel * config_.registration_voxel_factor;
  std::vector<Eigen::Vector3d> source = voxel_downsample(frame, source_voxel);
  while (source.size() < config_.min_registration_points &&
         source_voxel > voxel * config_.map_voxel_factor / 4) {
    source_voxel /= 2;
    source = voxel_downsample(points, source_voxel);
  }
  step.times.downsample = ms_since(t);
  step.map_points = frame.size();
  step.registration_points = source.size();

  const Eigen::Isometry3d predicted = pose_ * motion;
  Eigen::Isometry3d pose = predicted;
  if (!first && !map_.empty()) {
    const double sigma = threshold_.sigma();
    const RegistrationResult reg = register_scan(
        source, map_, predicted, std::min(3.0 * sigma, config_.max_correspondence_distance),
        std::max(sigma / 3.0, config_.min_kernel_scale), config_.registration);
    step.quality = quality_of(reg);
    if (reg.failed) {
      // Nothing to register to: stand still rather than extrapolate.
      ++summary_.failed;
      warn_once("failed", "registration found too few correspondences (first at scan " +
                              std::to_string(scan.stamp) + "); holding the last pose");
      pose = pose_;
    } else {
      pose = reg.pose;
      threshold_.add_deviation(predicted.inverse() * pose);
    }
    if (reg.degeneracy.degenerate()) ++summary_.degenerate;
    if (reg.degeneracy.vertical()) ++summary_.vertical_degenerate;
    vertical_unconstrained_ = reg.degeneracy.vertical();
  }
  step.times.registration = ms_since(t);

  std::vector<Eigen::Vector3d> world(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) world[i] = pose * frame[i];
  map_.update(world, pose.translation());
  step.times.map_update = ms_since(t);

  if (!first) {
    last_motion_ = pose_.inverse() * pose;
    last_motion_dt_ = dt;
    summary_.path_length_m += last_motion_.translation().norm();
  }
  pose_ = pose;
  last_stamp_ = scan.stamp;
  // Back from the middle of the sweep to its start with the new velocity.
  const Eigen::Isometry3d at_stamp =
      last_motion_dt_ > 0 && reference_time > 0
          ? pose * scale_motion(last_motion_, -reference_time / last_motion_dt_)
          : pose;
  step.accepted = true;
  step.pose = stamped(scan.stamp, at_stamp);
  trajectory_.push_back(step.pose);
  ++summary_.accepted;

  if (first || needs_keyframe(last_keyframe_pose_, pose, config_.keyframes)) {
    step.keyframe = true;
    last_keyframe_pose_ = pose;
    ++summary_.keyframes;
    if (config_.keep_keyframes) {
      Keyframe k;
      k.index = trajectory_.size() - 1;
      k.pose = pose;
      k.stamp = scan.stamp + reference_time;
      k.scan = deskewed_scan(scan, cropped.points, points);
      k.scan.stamp = k.stamp;
      k.quality = step.quality;
      keyframes_.push_back(std::move(k));
    }
  }
  summary_.total_ms += step.times.total();
  return step;
}

}  // namespace munes::odometry
